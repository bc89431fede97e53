import { useState } from 'react'
import { errorText, uploadFile } from './api-client'

export interface StoredFile {
  id: string
  filename: string
  media_type: string
  size: number
  sha256: string
}

interface Row {
  name: string
  fraction: number
  stored?: StoredFile
  error?: string
}

/** Drag-and-drop (or pick) files; each uploads with its own progress bar and its own error. */
export function UploadWidget({
  accept,
  label = 'Drop files here, or choose them',
  onUploaded,
}: {
  accept?: string
  label?: string
  onUploaded?: (file: StoredFile) => void
}) {
  const [rows, setRows] = useState<Row[]>([])
  const [over, setOver] = useState(false)

  const send = (files: FileList | null) => {
    if (!files) return
    Array.from(files).forEach((file) => {
      const name = file.name
      setRows((r) => [...r, { name, fraction: 0 }])
      const update = (patch: Partial<Row>) => setRows((r) => r.map((row) => (row.name === name ? { ...row, ...patch } : row)))
      uploadFile<StoredFile>('/api/files', file, (fraction) => update({ fraction }))
        .then((stored) => {
          update({ stored, fraction: 1 })
          onUploaded?.(stored)
        })
        .catch((e: unknown) => update({ error: errorText(e) }))
    })
  }

  return (
    <div
      className={`upload ${over ? 'upload-over' : ''}`}
      onDragOver={(e) => {
        e.preventDefault()
        setOver(true)
      }}
      onDragLeave={() => setOver(false)}
      onDrop={(e) => {
        e.preventDefault()
        setOver(false)
        send(e.dataTransfer.files)
      }}
    >
      <label>
        {label}
        <input type="file" multiple accept={accept} onChange={(e) => send(e.target.files)} />
      </label>
      <ul className="upload-rows">
        {rows.map((row) => (
          <li key={row.name}>
            <span>{row.name}</span>
            {row.error ? (
              <span role="alert" className="upload-error">{row.error}</span>
            ) : (
              <progress aria-label={`Upload of ${row.name}`} max={1} value={row.fraction} />
            )}
            {row.stored && <span className="upload-done">stored ({(row.stored.size / 1024).toFixed(1)} KiB)</span>}
          </li>
        ))}
      </ul>
    </div>
  )
}
