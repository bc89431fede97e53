import { type ReactNode, useState } from 'react'

/**
 * The one place a file comes in: a labelled file input that also takes files dropped on it, and is emptied after
 * each choice so that choosing the same file again (after a refusal, say) sends it again.
 */
export function FileDrop({
  accept,
  multiple = false,
  ariaLabel,
  className = 'upload',
  onFiles,
  children,
}: {
  accept?: string
  multiple?: boolean
  ariaLabel?: string
  /** ``upload`` (a dashed drop zone) by default; ``field inline`` for a compact one in a toolbar */
  className?: string
  onFiles: (files: File[]) => void
  children: ReactNode
}) {
  const [over, setOver] = useState(false)
  // a drop zone is a block: the dashed border of an inline label wraps its text only, not the input under it
  const zone = className.split(' ').includes('upload')
  const take = (list: FileList | null | undefined) => {
    const files = Array.from(list ?? [])
    if (files.length) onFiles(multiple ? files : files.slice(0, 1))
  }
  return (
    <label
      className={`${className}${over ? ' upload-over' : ''}`}
      style={zone ? { display: 'block' } : undefined}
      onDragOver={(e) => {
        e.preventDefault()
        setOver(true)
      }}
      onDragLeave={() => setOver(false)}
      onDrop={(e) => {
        e.preventDefault()
        setOver(false)
        take(e.dataTransfer.files)
      }}
    >
      {children}
      <input
        type="file"
        accept={accept}
        multiple={multiple}
        aria-label={ariaLabel}
        onChange={(e) => {
          take(e.target.files)
          e.target.value = ''
        }}
      />
    </label>
  )
}
