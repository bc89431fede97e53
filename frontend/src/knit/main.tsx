import { mount } from '@/common/mount'
import { ToolPage } from '@/common/tool-page'
import { ToolPreview } from '@/common/tool-preview'

mount(
  <ToolPage tool="knit">
    <ToolPreview
      what="Load a mesh (OBJ, PLY, STL, OFF), place composition rules, and get its quad layout: the stitch patches a knitting pattern is made from. Knitout and hand instructions are next."
      commands={['ecofab knit fixture hat --out /tmp/knit', 'ecofab knit layout /tmp/knit/hat.obj --rules /tmp/knit/hat.rules.json']}
      api="/api/knit/"
    />
  </ToolPage>,
)
