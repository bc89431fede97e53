/** The one HTTP client of the apps: JSON in and out, problem+json errors, retries for safe requests. */

export interface Problem {
  type?: string
  title: string
  status: number
  detail?: string
  code?: string
  errors?: Record<string, unknown>
  [extra: string]: unknown
}

export class ApiError extends Error {
  readonly problem: Problem
  constructor(problem: Problem) {
    super(problem.detail || problem.title)
    this.name = 'ApiError'
    this.problem = problem
  }
  get status(): number {
    return this.problem.status
  }
}

/** Whether a thrown value is a problem the server (or the network) reported. */
export function isApiError(e: unknown): e is ApiError {
  return e instanceof ApiError
}

/** Any thrown value as an ApiError: the server's problem as it is, anything else (a bug in the page) said plainly. */
export function toApiError(e: unknown): ApiError {
  if (isApiError(e)) return e
  return new ApiError({
    title: 'Something went wrong in this page',
    status: 0,
    code: 'client',
    detail: `${e instanceof Error ? e.message : String(e)}. Reload the page; your saved work is on the server.`,
  })
}

/** The one text for an error shown in a line: the server's explanation (what went wrong, what to do). */
export function errorText(e: unknown): string {
  const { detail, title } = toApiError(e).problem
  return detail || title
}

/** Turn any failed response into a Problem, whether or not the server sent problem+json. */
export async function problemFrom(res: Response): Promise<Problem> {
  const text = await res.text()
  try {
    const body = JSON.parse(text) as Partial<Problem>
    if (body && typeof body === 'object' && (body.title || body.detail)) {
      return { title: body.title ?? res.statusText, status: body.status ?? res.status, ...body } as Problem
    }
  } catch {
    // not JSON: a proxy's HTML error page, say; fall through to a generic problem
  }
  return { title: res.statusText || 'Request failed', status: res.status, detail: text.slice(0, 300) || undefined }
}

export function networkProblem(err: unknown): Problem {
  const why = err instanceof Error ? err.message : String(err)
  return {
    title: 'Cannot reach the ecofab server',
    status: 0,
    code: 'network',
    detail: `${why}. Check that the server is running and your connection is up, then try again.`,
  }
}

export interface RequestOptions {
  method?: string
  body?: unknown
  signal?: AbortSignal
  /** retries after a network error or a 502/503/504; defaults to 2 for GET and DELETE, 0 otherwise */
  retries?: number
  fetchImpl?: typeof fetch
  sleep?: (ms: number) => Promise<void>
}

const RETRYABLE = new Set([502, 503, 504])
const defaultSleep = (ms: number) => new Promise<void>((r) => setTimeout(r, ms))

/** The session's CSRF token (accounts mode sets the readable ``ecofab_csrf`` cookie at sign-in), sent with every
 * change: a page of another site cannot read it, so it cannot make changes in the user's name. */
export function csrfToken(cookies: string = typeof document === 'undefined' ? '' : document.cookie): string | null {
  const m = /(?:^|;\s*)ecofab_csrf=([^;]*)/.exec(cookies)
  return m ? decodeURIComponent(m[1]) : null
}

const UNSAFE = new Set(['POST', 'PUT', 'PATCH', 'DELETE'])
/** Fired when the server says the session is gone (401): the page shows the sign-in form again. */
export const SIGNED_OUT_EVENT = 'ecofab:signed-out'

function signedOut(status: number) {
  if (status === 401 && typeof window !== 'undefined') window.dispatchEvent(new Event(SIGNED_OUT_EVENT))
}

export async function request<T>(path: string, opts: RequestOptions = {}): Promise<T> {
  const method = opts.method ?? 'GET'
  const retries = opts.retries ?? (method === 'GET' || method === 'DELETE' ? 2 : 0)
  const doFetch = opts.fetchImpl ?? fetch
  const sleep = opts.sleep ?? defaultSleep
  const init: RequestInit = { method, signal: opts.signal, headers: { Accept: 'application/json' } }
  const csrf = UNSAFE.has(method) ? csrfToken() : null
  if (csrf) init.headers = { ...init.headers, 'X-CSRF-Token': csrf }
  if (opts.body !== undefined) {
    init.body = JSON.stringify(opts.body)
    init.headers = { ...init.headers, 'Content-Type': 'application/json' }
  }
  for (let attempt = 0; ; attempt++) {
    let res: Response
    try {
      res = await doFetch(path, init)
    } catch (err) {
      if (opts.signal?.aborted) throw err
      if (attempt < retries) {
        await sleep(300 * 2 ** attempt)
        continue
      }
      throw new ApiError(networkProblem(err))
    }
    if (res.ok) {
      return (res.status === 204 ? undefined : await res.json()) as T
    }
    if (RETRYABLE.has(res.status) && attempt < retries) {
      await sleep(300 * 2 ** attempt)
      continue
    }
    signedOut(res.status)
    throw new ApiError(await problemFrom(res))
  }
}

export const api = {
  get: <T>(path: string, opts?: RequestOptions) => request<T>(path, { ...opts, method: 'GET' }),
  post: <T>(path: string, body: unknown, opts?: RequestOptions) => request<T>(path, { ...opts, method: 'POST', body }),
  del: <T>(path: string, opts?: RequestOptions) => request<T>(path, { ...opts, method: 'DELETE' }),
}

/** Upload one file as multipart/form-data, reporting the fraction sent (XHR: fetch has no upload progress). */
export function uploadFile<T>(
  path: string,
  file: File,
  onProgress: (fraction: number) => void,
  field = 'file',
  extra: Record<string, string> = {},
): Promise<T> {
  return new Promise<T>((resolve, reject) => {
    const xhr = new XMLHttpRequest()
    xhr.open('POST', path)
    xhr.setRequestHeader('Accept', 'application/json')
    const csrf = csrfToken()
    if (csrf) xhr.setRequestHeader('X-CSRF-Token', csrf)
    xhr.upload.onprogress = (e) => {
      if (e.lengthComputable) onProgress(e.loaded / e.total)
    }
    xhr.onerror = () => reject(new ApiError(networkProblem(new Error(`upload of ${file.name} failed`))))
    xhr.onload = () => {
      const res = new Response(xhr.responseText, { status: xhr.status, statusText: xhr.statusText })
      if (xhr.status >= 200 && xhr.status < 300) {
        onProgress(1)
        resolve(JSON.parse(xhr.responseText) as T)
      } else {
        signedOut(xhr.status)
        problemFrom(res).then((p) => reject(new ApiError(p)))
      }
    }
    const form = new FormData()
    form.append(field, file)
    for (const [key, value] of Object.entries(extra)) form.append(key, value)
    xhr.send(form)
  })
}

/** Field errors as readable lines: {"params": {"limit": ["too big"]}} → ["params.limit: too big"]. */
export function flattenErrors(errors: Record<string, unknown> | undefined, prefix = ''): string[] {
  if (!errors) return []
  return Object.entries(errors).flatMap(([key, value]) => {
    const path = prefix ? `${prefix}.${key}` : key
    if (Array.isArray(value) && value.every((v) => typeof v === 'string')) return [`${path}: ${value.join(' ')}`]
    if (value && typeof value === 'object' && !Array.isArray(value)) return flattenErrors(value as Record<string, unknown>, path)
    return [`${path}: ${typeof value === 'string' ? value : JSON.stringify(value)}`]
  })
}
