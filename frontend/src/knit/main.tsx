import { mount } from '@/common/mount'
import { ToolPlaceholder } from '@/common/tool-placeholder'

mount(<ToolPlaceholder tool="knit" />)
