// The /api/docs page: Swagger UI on ecofab's OpenAPI 3.1 document. An external script, not an inline one, so the
// page runs under the same script policy as the others (script-src 'self').
/* global SwaggerUIBundle */

// Two fixes of Swagger UI's outline, for a screen reader's lists of headings and landmarks (axe): its title is an
// h1 and each tag an h3, so an h2 over the operations; and its title block stands outside every landmark, so it is
// a named region
function Outline(system) {
  const h = system.React.createElement
  return {
    wrapComponents: {
      InfoContainer: (Original) => (props) =>
        h('section', { 'aria-label': 'About the API' }, h(Original, props)),
      operations: (Original) => (props) =>
        h('div', null,
          h('h2', { id: 'ecofab-endpoints', className: 'ecofab-endpoints' }, 'Endpoints, by tool'),
          h(Original, props)),
    },
  }
}

window.addEventListener('DOMContentLoaded', () => {
  window.ui = SwaggerUIBundle({
    url: '/api/openapi.json',
    dom_id: '#swagger-ui',
    // no deep links: Swagger UI puts each operation's link inside the button that opens it (a control in a
    // control, which keyboards and screen readers cannot reach on its own)
    deepLinking: false,
    presets: [SwaggerUIBundle.presets.apis],
    plugins: [Outline],
    layout: 'BaseLayout',
    // no request to an outside validator (its badge): ecofab runs offline
    validatorUrl: null,
    defaultModelsExpandDepth: 0,
  })
})
