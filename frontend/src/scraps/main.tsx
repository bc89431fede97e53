import { mount } from '@/common/mount'
import { ToolPlaceholder } from '@/common/tool-placeholder'
import { ScrapsScreen } from './components/scraps-screen'

mount(
  <ToolPlaceholder tool="scraps">
    <ScrapsScreen />
  </ToolPlaceholder>,
)
