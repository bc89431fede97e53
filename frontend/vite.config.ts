import { defineConfig } from 'vitest/config'
import react from '@vitejs/plugin-react'
import { resolve } from 'node:path'

const here = import.meta.dirname
const pages = ['lca', 'knit', 'hacks', 'scraps']

export default defineConfig({
  plugins: [react()],
  resolve: { alias: { '@': resolve(here, 'src') } },
  build: {
    rollupOptions: {
      input: {
        main: resolve(here, 'index.html'),
        ...Object.fromEntries(pages.map((p) => [p, resolve(here, p, 'index.html')])),
      },
    },
  },
  // `npm run dev` serves the pages with hot reload and sends /api to `ecofab serve`
  server: { proxy: { '/api': 'http://127.0.0.1:8000' } },
  test: { environment: 'node', include: ['src/**/*.test.ts'] },
})
