// ESLint for the React apps (make lint). TypeScript 7's compiler has no JavaScript API for typescript-eslint yet,
// so Babel parses the TS/TSX syntax here; `tsc --noEmit` checks the types.
import js from '@eslint/js'
import babelParser from '@babel/eslint-parser'
import reactHooks from 'eslint-plugin-react-hooks'
import globals from 'globals'

export default [
  { ignores: ['dist/**', 'node_modules/**', 'src/**/api-types.ts'] },
  js.configs.recommended,
  {
    files: ['src/**/*.{ts,tsx}'],
    languageOptions: {
      parser: babelParser,
      parserOptions: {
        requireConfigFile: false,
        babelOptions: {
          babelrc: false,
          configFile: false,
          presets: [['@babel/preset-typescript', { isTSX: true, allExtensions: true }], '@babel/preset-react'],
        },
      },
      globals: { ...globals.browser },
    },
    plugins: { 'react-hooks': reactHooks },
    rules: {
      // the rules of hooks and complete effect dependencies; the React Compiler's stricter rules (refs during
      // render, set-state-in-effect, immutability) are not adopted: this code does not use the compiler
      'react-hooks/rules-of-hooks': 'error',
      'react-hooks/exhaustive-deps': 'error',
      // type-only names (interfaces, type aliases, generics) are not values Babel's scope analysis can see
      'no-unused-vars': 'off',
      'no-undef': 'off',
    },
  },
]
