import { errorText } from './api-client'
import type { ApiError } from './api-client'

export interface FailedAction {
  label: string
  error: ApiError
  retry: () => void
}

/** A request that could not reach the server (or the server failed): say so, and offer to send it again. */
export function RetryBanner({ failed, onDismiss }: { failed: FailedAction | null; onDismiss: () => void }) {
  if (!failed) return null
  return (
    <div role="alert" className="error-banner retry-banner">
      <strong>Could not {failed.label}.</strong>
      <p>{errorText(failed.error)} Nothing was lost: your design is as it was before.</p>
      <button type="button" onClick={failed.retry}>
        Retry
      </button>{' '}
      <button type="button" className="secondary" onClick={onDismiss}>
        Dismiss
      </button>
    </div>
  )
}
