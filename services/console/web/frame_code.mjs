// Reads the code the renderer draws into every frame (libs/render/frame_code.hpp): 24 x 4 blocks of 8 x 8
// pixels at the top-left corner, black 0 / white 1, MSB first: sequence (32 bits), stamp in microseconds
// (56 bits), CRC-8 (polynomial 0x07) of the 11 bytes before it.
export const BLOCK = 8, COLUMNS = 24, ROWS = 4;

function crc8(bytes, n) {
  let crc = 0;
  for (let i = 0; i < n; i++) {
    crc ^= bytes[i];
    for (let k = 0; k < 8; k++) crc = (crc & 0x80) ? ((crc << 1) ^ 0x07) & 0xff : (crc << 1) & 0xff;
  }
  return crc;
}

// imageData: an ImageData of at least 192 x 32 pixels taken at the frame's top-left corner.
export function readFrameCode(imageData) {
  const { data, width } = imageData;
  const bytes = new Uint8Array(12);
  for (let bit = 0; bit < COLUMNS * ROWS; bit++) {
    const bx = (bit % COLUMNS) * BLOCK, by = Math.floor(bit / COLUMNS) * BLOCK;
    let sum = 0;
    for (let y = by + 2; y < by + 6; y++)
      for (let x = bx + 2; x < bx + 6; x++) {
        const i = (y * width + x) * 4;
        sum += data[i] + data[i + 1] + data[i + 2];
      }
    if (sum / (16 * 3) > 127.5) bytes[bit >> 3] |= 1 << (7 - (bit & 7));
  }
  if (crc8(bytes, 11) !== bytes[11]) return null;
  const sequence = ((bytes[0] << 24) >>> 0) + (bytes[1] << 16) + (bytes[2] << 8) + bytes[3];
  let stampUs = 0;
  // Epoch microseconds are about 2^51 today, below the 2^53 that a double holds exactly.
  for (let i = 4; i < 11; i++) stampUs = stampUs * 256 + bytes[i];
  return { sequence, stampUs };
}
