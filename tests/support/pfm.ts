/**
 * Reads a Portable Float Map (PFM): the linear reference images of `tests/data/reference/`, as
 * scripts/reference/render_mitsuba.py writes them. "PF" (RGB), the width and height, a scale
 * whose sign gives the byte order (negative: little-endian), then float32 rows from the bottom up.
 */

/** A linear RGB image, rows top to bottom, 3 floats per pixel. */
export interface LinearImage {
  readonly width: number;
  readonly height: number;
  readonly rgb: Float32Array;
}

export function readPfm(bytes: Uint8Array): LinearImage {
  // The header is three whitespace-ended ASCII fields after "PF": width, height, scale.
  const fields: string[] = [];
  let at = 0;
  let field = '';
  while (fields.length < 4 && at < bytes.length) {
    const c = String.fromCharCode(bytes[at++]);
    if (/\s/.test(c)) {
      if (field) fields.push(field);
      field = '';
    } else field += c;
  }
  const [magic, widthText, heightText, scaleText] = fields;
  if (magic !== 'PF') throw new Error(`not an RGB PFM (it starts with ${JSON.stringify(magic)})`);
  const width = Number(widthText);
  const height = Number(heightText);
  const scale = Number(scaleText);
  if (!(Number.isInteger(width) && width > 0 && Number.isInteger(height) && height > 0 && scale !== 0)) {
    throw new Error(`a PFM header of ${JSON.stringify(fields.slice(1).join(' '))} names no image`);
  }
  const floats = width * height * 3;
  if (bytes.length - at !== floats * 4) throw new Error(`a ${width}×${height} PFM holds ${floats * 4} bytes of pixels, this one ${bytes.length - at}`);
  const view = new DataView(bytes.buffer, bytes.byteOffset + at, floats * 4);
  const littleEndian = scale < 0;
  const rgb = new Float32Array(floats);
  for (let row = 0; row < height; row++) {
    const from = (height - 1 - row) * width * 3;
    for (let i = 0; i < width * 3; i++) rgb[row * width * 3 + i] = view.getFloat32((from + i) * 4, littleEndian);
  }
  return { width, height, rgb };
}
