import iotBoard from '../samples/arduino_IoT_temp_sensor.brd?url'
import proMicroBoard from '../samples/sparkfun_Pro_Micro_v13.brd?url'

/** The two sample boards the page offers a newcomer (frontend/src/lca/samples/README.md): design A, then B. */
export const SAMPLE_BOARDS = [
  { url: iotBoard, name: 'arduino_IoT_temp_sensor.brd' },
  { url: proMicroBoard, name: 'sparkfun_Pro_Micro_v13.brd' },
] as const

/** A sample board as the File a person would have chosen (read from the page's own bundle, never a CDN). */
export async function sampleFile({ url, name }: { url: string; name: string }): Promise<File> {
  const resp = await fetch(url)
  if (!resp.ok) throw new Error(`the sample board ${name} could not be read (HTTP ${resp.status})`)
  return new File([await resp.blob()], name)
}
