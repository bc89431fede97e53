import { mount } from '@/common/mount'
import { ToolPage } from '@/common/tool-page'
import { ScrapsScreen } from './components/scraps-screen'

mount(
  <ToolPage tool="scraps">
    <ScrapsScreen />
  </ToolPage>,
)
