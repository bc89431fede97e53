import { useState } from 'react'
import { errorText, uploadFile } from './api-client'
import { FileDrop } from './file-drop'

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

/** Drag-and-drop (or pick) files into the file store; each uploads with its own progress bar and its own error. */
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

  const send = (files: File[]) => {
    files.forEach((file) => {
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
    <div>
      <FileDrop multiple accept={accept} onFiles={send}>
        {label}
      </FileDrop>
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
