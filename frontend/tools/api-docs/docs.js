// The /api/docs page: Swagger UI on ecofab's OpenAPI 3.1 document. An external script, not an inline one, so the
// page runs under the same script policy as the others (script-src 'self').
/* global SwaggerUIBundle */
window.addEventListener('DOMContentLoaded', () => {
  window.ui = SwaggerUIBundle({
    url: '/api/openapi.json',
    dom_id: '#swagger-ui',
    deepLinking: true,
    presets: [SwaggerUIBundle.presets.apis],
    layout: 'BaseLayout',
    // no request to an outside validator (its badge): ecofab runs offline
    validatorUrl: null,
    defaultModelsExpandDepth: 0,
  })
})
