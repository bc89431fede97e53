import { mount } from '@/common/mount'
import { ToolPage } from '@/common/tool-page'
import { ToolPreview } from '@/common/tool-preview'

mount(
  <ToolPage tool="hacks">
    <ToolPreview
      what="Write a fixture as a FabHaL program (parts from the 56-part library, their connections and the target pose); the solver closes its loops, hangs it under gravity and says whether it reaches the target, stands short of it or falls apart — and why."
      commands={[
        'ecofab hacks check examples/hacks/bird_feeder.fabhal',
        'ecofab hacks solve examples/hacks/bird_feeder.fabhal',
        'ecofab hacks search examples/hacks/search/clip_lights.fabhal --param N=3,4',
      ]}
      api="/api/hacks/"
    />
  </ToolPage>,
)
