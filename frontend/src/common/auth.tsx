import { useQuery, useQueryClient } from '@tanstack/react-query'
import { type FormEvent, type ReactNode, useEffect, useState } from 'react'
import { SIGNED_OUT_EVENT, api, errorText, request } from './api-client'
import type { components } from './api-types'

export type Me = components['schemas']['Me']

const ME = ['auth', 'me']

/** Who is signed in (local mode: the one local user), as server state the whole page shares. */
export function useMe() {
  const client = useQueryClient()
  const query = useQuery({ queryKey: ME, queryFn: () => api.get<Me>('/api/auth/me') })
  useEffect(() => {
    // a 401 from any request (the session expired, or the password changed elsewhere): ask again
    const again = () => void client.invalidateQueries({ queryKey: ME })
    window.addEventListener(SIGNED_OUT_EVENT, again)
    return () => window.removeEventListener(SIGNED_OUT_EVENT, again)
  }, [client])
  // a server that cannot be reached says so in the page's own error banners: the page is shown, not withheld
  return { me: query.data ?? null, failed: query.isError }
}

/** What the pages keep in this browser for their user (a FabHacks draft, the design or set last open): keys
 * under this prefix, plus the name of the user they belong to. */
const PAGE_MEMORY_PREFIX = 'ecofab.'
const PAGE_MEMORY_OWNER = 'ecofab.user'

/** A browser shared by several people keeps nothing of one for the next: on sign-out, or when someone else signs
 * in (the last one's session expired without a sign-out), the pages' memory of the last user is forgotten. */
function keepPageMemoryFor(user: string | null) {
  if (user === null || localStorage.getItem(PAGE_MEMORY_OWNER) !== user) {
    for (const key of Object.keys(localStorage)) if (key.startsWith(PAGE_MEMORY_PREFIX)) localStorage.removeItem(key)
  }
  if (user !== null) localStorage.setItem(PAGE_MEMORY_OWNER, user)
}

/** Who is signed in changed: forget every other user's server state and show the new state at once. The query
 * of who is signed in is set, not reset, so the page never blanks and a form being typed into is never remounted. */
function useSwitchUser() {
  const client = useQueryClient()
  return (me: Me) => {
    keepPageMemoryFor(me.user)
    client.removeQueries({ predicate: (q) => q.queryKey[0] !== ME[0] })
    client.setQueryData<Me>(ME, me)
  }
}

function SignIn({ onDone }: { onDone: (me: Me) => void }) {
  const [name, setName] = useState('')
  const [password, setPassword] = useState('')
  const [error, setError] = useState<string | null>(null)
  const [busy, setBusy] = useState(false)
  const submit = async (e: FormEvent) => {
    e.preventDefault()
    setBusy(true)
    setError(null)
    try {
      onDone(await api.post<Me>('/api/auth/login', { name, password }))
    } catch (err) {
      setError(errorText(err))
    } finally {
      setBusy(false)
    }
  }
  return (
    <section className="card sign-in" aria-labelledby="sign-in-title">
      <h1 id="sign-in-title">Sign in</h1>
      <p className="muted">This ecofab is shared: sign in to see and make your own designs.</p>
      <form onSubmit={(e) => void submit(e)}>
        <label>
          Name <input autoComplete="username" value={name} onChange={(e) => setName(e.target.value)} required />
        </label>
        <label>
          Password{' '}
          <input
            type="password"
            autoComplete="current-password"
            value={password}
            onChange={(e) => setPassword(e.target.value)}
            required
          />
        </label>
        {error && (
          <p role="alert" className="upload-error">
            {error}
          </p>
        )}
        <button type="submit" disabled={busy}>
          {busy ? 'Signing in…' : 'Sign in'}
        </button>
      </form>
      <p className="muted">No account? Ask the person who runs this server to add you (ecofab users add).</p>
    </section>
  )
}

function PasswordChange({ onClose }: { onClose: () => void }) {
  const [current, setCurrent] = useState('')
  const [next, setNext] = useState('')
  const [message, setMessage] = useState<{ ok: boolean; text: string } | null>(null)
  const submit = async (e: FormEvent) => {
    e.preventDefault()
    try {
      await request<void>('/api/auth/password', { method: 'POST', body: { current, new: next } })
      setMessage({ ok: true, text: 'Your password is changed; other sessions are signed out.' })
      setCurrent('')
      setNext('')
    } catch (err) {
      setMessage({ ok: false, text: errorText(err) })
    }
  }
  return (
    <form className="card password-change" aria-label="Change your password" onSubmit={(e) => void submit(e)}>
      <label>
        Current password{' '}
        <input type="password" autoComplete="current-password" value={current} onChange={(e) => setCurrent(e.target.value)} required />
      </label>
      <label>
        New password (10 characters or more){' '}
        <input type="password" autoComplete="new-password" value={next} onChange={(e) => setNext(e.target.value)} required />
      </label>
      {message && (
        <p role={message.ok ? 'status' : 'alert'} className={message.ok ? 'notice' : 'upload-error'}>
          {message.text}
        </p>
      )}
      <button type="submit">Change password</button>{' '}
      <button type="button" className="secondary" onClick={onClose}>
        Close
      </button>
    </form>
  )
}

/** In accounts mode: the page only for a signed-in user, with who they are and Sign out / Change password in the
 * header; local mode: the page as it is. */
export function SignedIn({ children }: { children: ReactNode }) {
  const { me, failed } = useMe()
  const switchUser = useSwitchUser()
  const [changing, setChanging] = useState(false)
  if (!me) return failed ? <>{children}</> : null
  if (me.mode !== 'accounts') return <>{children}</>
  if (!me.user) return <SignIn onDone={switchUser} />
  const signedOut: Me = { ...me, user: null, admin: false, csrf: null }
  return (
    <>
      <p className="account-bar" data-testid="account">
        Signed in as <strong>{me.user}</strong>
        {me.admin ? ' (admin)' : ''} ·{' '}
        <button type="button" className="linklike" onClick={() => setChanging((c) => !c)}>
          Change password
        </button>{' '}
        ·{' '}
        <button
          type="button"
          className="linklike"
          onClick={() => {
            setChanging(false)
            void request<void>('/api/auth/logout', { method: 'POST' }).finally(() => switchUser(signedOut))
          }}
        >
          Sign out
        </button>
      </p>
      {changing && <PasswordChange onClose={() => setChanging(false)} />}
      {children}
    </>
  )
}
