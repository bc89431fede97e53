import { mount } from '@/common/mount'
import { ToolPage } from '@/common/tool-page'
import { HacksApp } from './components/hacks-app'
import './hacks.css'

mount(
  <ToolPage tool="hacks">
    <HacksApp />
  </ToolPage>,
)
