import { useState } from 'react'
import { errorText } from '@/common/api-client'
import { type Design, uploadDesign } from '../api/lca'

/**
 * A design's file sent to the server (EAGLE, KiCad or a BOM) with its progress and what went wrong; a BOM has no
 * outline, so its board (width × height mm, and copper layers when given: the server assumes its default
 * otherwise) goes with it once both sides are typed.
 */
export function useDesignUpload(onChange: (d: Design) => void, onStart?: () => void, onDone?: () => void) {
  const [progress, setProgress] = useState<number | null>(null)
  const [error, setError] = useState<string | null>(null)
  const [bom, setBom] = useState({ board_width_mm: '', board_height_mm: '', layers: '' })

  const send = async (file: File | undefined) => {
    if (!file) return
    onStart?.()
    setError(null)
    setProgress(0)
    try {
      const given = Object.fromEntries(Object.entries(bom).filter(([, v]) => v.trim() !== ''))
      const board = file.name.toLowerCase().endsWith('.csv') && bom.board_width_mm && bom.board_height_mm ? given : undefined
      onChange(await uploadDesign(file, setProgress, board))
    } catch (e) {
      setError(errorText(e))
    } finally {
      setProgress(null)
      onDone?.()
    }
  }
  return { progress, error, bom, setBom, send }
}
