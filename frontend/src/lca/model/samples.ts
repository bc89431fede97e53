import unoWifiBoard from '../samples/arduino_UNOWiFiREV2V4.0.brd?url'
import mkrFoxBoard from '../samples/arduino_MKRFox1200V2.0.brd?url'

/** The two sample boards the page offers a newcomer (frontend/src/lca/samples/README.md): design A, then B. */
export const SAMPLE_BOARDS = [
  { url: unoWifiBoard, name: 'arduino_UNOWiFiREV2V4.0.brd' },
  { url: mkrFoxBoard, name: 'arduino_MKRFox1200V2.0.brd' },
] as const

/** A sample board as the File a person would have chosen (read from the page's own bundle, never a CDN). */
export async function sampleFile({ url, name }: { url: string; name: string }): Promise<File> {
  const resp = await fetch(url)
  if (!resp.ok) throw new Error(`the sample board ${name} could not be read (HTTP ${resp.status})`)
  return new File([await resp.blob()], name)
}
