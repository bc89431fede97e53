import { mount } from '@/common/mount'
import { ToolPlaceholder } from '@/common/tool-placeholder'
import { LcaApp } from './components/lca-app'

mount(
  <ToolPlaceholder tool="lca">
    <LcaApp />
  </ToolPlaceholder>,
)
