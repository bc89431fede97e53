import { mount } from '@/common/mount'
import { ToolPage } from '@/common/tool-page'
import { LcaApp } from './components/lca-app'
import './lca.css'

mount(
  <ToolPage tool="lca">
    <LcaApp />
  </ToolPage>,
)
