import { type ApiError, flattenErrors } from './api-client'

/** Shows what went wrong and what to do, from the server's problem+json (never a stack trace). */
export function ErrorBanner({ error, onDismiss }: { error: ApiError | null; onDismiss?: () => void }) {
  if (!error) return null
  const { title, detail, errors } = error.problem
  return (
    <div role="alert" className="error-banner">
      <strong>{title}</strong>
      {detail && <p>{detail}</p>}
      {errors && (
        <ul>
          {flattenErrors(errors).map((line) => (
            <li key={line}>{line}</li>
          ))}
        </ul>
      )}
      {onDismiss && (
        <button type="button" onClick={onDismiss}>
          Dismiss
        </button>
      )}
    </div>
  )
}
