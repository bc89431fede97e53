import { Component, type ErrorInfo, type ReactNode } from 'react'

/**
 * What a tool's page shows when its own code breaks while drawing (a bug, an answer it did not expect): the tool's
 * name, what to do, and a way to try again, instead of an empty page. The header and the other tools stay usable;
 * server problems are shown where they happen (ErrorBanner), never here.
 */
export class ErrorBoundary extends Component<{ name: string; children: ReactNode }, { error: Error | null }> {
  state: { error: Error | null } = { error: null }

  static getDerivedStateFromError(error: Error) {
    return { error }
  }

  componentDidCatch(error: Error, info: ErrorInfo) {
    console.error(`${this.props.name} page failed`, error, info.componentStack)
  }

  render() {
    if (!this.state.error) return this.props.children
    return (
      <section className="card" role="alert" aria-label={`${this.props.name} failed`}>
        <h2>{this.props.name} stopped working</h2>
        <p>
          Something on this page went wrong ({this.state.error.message || 'an unexpected error'}). What you saved is
          kept on the server.
        </p>
        <p>
          <button type="button" onClick={() => this.setState({ error: null })}>Try again</button>{' '}
          <button type="button" onClick={() => window.location.reload()}>Reload the page</button>
        </p>
      </section>
    )
  }
}
