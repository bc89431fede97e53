import { mount } from '@/common/mount'
import { ToolPage } from '@/common/tool-page'
import { KnitApp } from './components/knit-app'
import './knit.css'

mount(
  <ToolPage tool="knit">
    <KnitApp />
  </ToolPage>,
)
