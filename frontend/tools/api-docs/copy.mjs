// Puts the API docs viewer into dist/api-docs (run by `npm run build`, after vite build): Swagger UI's prebuilt
// bundle from the swagger-ui-dist package (no CDN: ecofab runs offline) and ecofab's own start-up script and styles
// beside it. The backend serves this folder at /api/docs-assets/ and the page itself at /api/docs.
import { copyFileSync, mkdirSync } from 'node:fs'
import { createRequire } from 'node:module'
import { dirname, join } from 'node:path'

const here = import.meta.dirname
const out = join(here, '..', '..', 'dist', 'api-docs')
const vendor = dirname(createRequire(import.meta.url).resolve('swagger-ui-dist/package.json'))

mkdirSync(out, { recursive: true })
// the bundle, its styles, and the licence texts it must travel with (Apache-2.0: LICENSE and NOTICE)
for (const name of ['swagger-ui-bundle.js', 'swagger-ui-bundle.js.LICENSE.txt', 'swagger-ui.css', 'LICENSE', 'NOTICE']) {
  copyFileSync(join(vendor, name), join(out, name))
}
for (const name of ['docs.js', 'docs.css']) {
  copyFileSync(join(here, name), join(out, name))
}
console.log(`api docs: Swagger UI ${createRequire(import.meta.url)('swagger-ui-dist/package.json').version} -> ${out}`)
