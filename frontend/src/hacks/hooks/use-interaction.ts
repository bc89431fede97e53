import { useState } from 'react'
import type { ShowAt } from '../components/program-editor'
import type { Pending } from './use-scene'

/** How the person is working in the scene: a pending click (a part waiting for where it goes, or a primitive for
 * the one it joins), the part selected, whether primitives are shown to connect, the view's fit and designed
 * pose, the gizmo (on which frame, moving or turning it), the object tagger, and the program line asked for. */
export function useInteraction() {
  const [pending, setPending] = useState<Pending>(null)
  const [selectedPart, setSelectedPart] = useState<string | null>(null)
  const [fitSignal, setFitSignal] = useState(0)
  // the primitives are shown (as handles to click) only while connecting: otherwise they hide the parts
  const [connecting, setConnecting] = useState(false)
  const [showDesigned, setShowDesigned] = useState(true)
  const [gizmoOn, setGizmoOn] = useState<'start' | 'target' | null>(null)
  const [gizmoMode, setGizmoMode] = useState<'translate' | 'rotate'>('translate')
  const [tagging, setTagging] = useState(false)
  const [showAt, setShowAt] = useState<ShowAt | null>(null)
  const cancel = () => {
    setPending(null)
    setConnecting(false)
  }
  return {
    pending, setPending, selectedPart, setSelectedPart, fitSignal, fit: () => setFitSignal((n) => n + 1), connecting,
    setConnecting, showDesigned, setShowDesigned, gizmoOn, setGizmoOn, gizmoMode, setGizmoMode, tagging, setTagging,
    showAt, showLine: (line: number) => setShowAt({ line, seq: Date.now() }), cancel,
    showHandles: connecting || pending !== null,
  }
}

export type Interaction = ReturnType<typeof useInteraction>
