// Point-cloud readers for the demo: PLY (ascii, binary_little_endian, binary_big_endian; any
// property types; other elements skipped) and XYZ (ASCII columns, x y z first).
//
// The coordinates must be exactly the float64 values the Rust readers give:
// * binary values are read exactly and widened to float64;
// * ASCII tokens are parsed as pitsil-io does: the correctly rounded double (Number()), then
//   rounded to float32 (Math.fround) for a `float` property.
//
// The page reads files with pitsil-io itself (compiled into the wasm module, see
// crates/wasm `readCloud`); this JS reader is the fallback (`?parser=js`) and a cross-check in
// the Node tests.
//
// parseCloud returns { positions: Float64Array (finite points only, xyz interleaved),
// fileIndex: Uint32Array | null (file position of each kept point; null when none dropped),
// total, dropped, format }. Errors are thrown as Error with a message for the user.

const TYPES = {
  char: ['i8', 1], int8: ['i8', 1],
  uchar: ['u8', 1], uint8: ['u8', 1],
  short: ['i16', 2], int16: ['i16', 2],
  ushort: ['u16', 2], uint16: ['u16', 2],
  int: ['i32', 4], int32: ['i32', 4],
  uint: ['u32', 4], uint32: ['u32', 4],
  float: ['f32', 4], float32: ['f32', 4],
  double: ['f64', 8], float64: ['f64', 8],
};

/** Parses a file's bytes; `name` picks the format when the content does not (".ply", ".xyz"). */
export function parseCloud(name, bytes) {
  if (!(bytes instanceof Uint8Array)) bytes = new Uint8Array(bytes);
  if (bytes.length === 0) throw new Error(`${name}: the file is empty`);
  const lower = String(name).toLowerCase();
  if (lower.endsWith('.gz') || (bytes[0] === 0x1f && bytes[1] === 0x8b)) {
    throw new Error(`${name}: gzip-compressed files are not supported here; unpack it first`);
  }
  const magic = String.fromCharCode(...bytes.subarray(0, 4));
  if (magic === 'ply\n' || magic === 'ply\r') return parsePly(name, bytes);
  if (lower.endsWith('.ply')) throw new Error(`${name}: not a PLY file (it does not start with "ply")`);
  if (/\.(xyz|txt|asc|csv)$/.test(lower)) return parseXyz(name, bytes);
  throw new Error(`${name}: unknown format; use PLY (.ply) or XYZ (.xyz)`);
}

export function finish(format, xyz, total) {
  // Drop points with a non-finite coordinate, as the CLI does; keep their file positions.
  let dropped = 0;
  for (let i = 0; i < total; i++) {
    if (!(Number.isFinite(xyz[3 * i]) && Number.isFinite(xyz[3 * i + 1]) && Number.isFinite(xyz[3 * i + 2]))) dropped++;
  }
  if (dropped === 0) return { positions: xyz, fileIndex: null, total, dropped, format };
  const positions = new Float64Array(3 * (total - dropped));
  const fileIndex = new Uint32Array(total - dropped);
  let k = 0;
  for (let i = 0; i < total; i++) {
    const x = xyz[3 * i], y = xyz[3 * i + 1], z = xyz[3 * i + 2];
    if (Number.isFinite(x) && Number.isFinite(y) && Number.isFinite(z)) {
      positions[3 * k] = x; positions[3 * k + 1] = y; positions[3 * k + 2] = z;
      fileIndex[k++] = i;
    }
  }
  return { positions, fileIndex, total, dropped, format };
}

// ---------------------------------------------------------------- PLY

function parseHeader(name, bytes) {
  // The header is ASCII up to and including the line "end_header".
  let end = -1;
  const limit = Math.min(bytes.length, 1 << 20);
  for (let i = 0; i + 10 <= limit; i++) {
    if (bytes[i] === 0x65 && (i === 0 || bytes[i - 1] === 0x0a || bytes[i - 1] === 0x0d) &&
        String.fromCharCode(...bytes.subarray(i, i + 10)) === 'end_header') {
      let j = i + 10;
      while (j < bytes.length && (bytes[j] === 0x20 || bytes[j] === 0x09)) j++;
      if (bytes[j] === 0x0d) j++;
      if (bytes[j] === 0x0a) j++;
      end = j;
      break;
    }
  }
  if (end < 0) throw new Error(`${name}: PLY header has no "end_header" line`);
  const text = new TextDecoder('latin1').decode(bytes.subarray(0, end));
  const lines = text.split(/\r?\n|\r/);
  let format = null;
  const elements = [];
  for (let ln = 1; ln < lines.length; ln++) {
    const line = lines[ln].trim();
    if (line === '' || line === 'end_header') continue;
    const w = line.split(/\s+/);
    const where = `${name}: PLY header line ${ln + 1}`;
    switch (w[0]) {
      case 'comment': case 'obj_info': break;
      case 'format':
        if (!['ascii', 'binary_little_endian', 'binary_big_endian'].includes(w[1])) {
          throw new Error(`${where}: unknown format "${w[1]}"`);
        }
        format = w[1];
        break;
      case 'element': {
        const count = Number(w[2]);
        if (w.length < 3 || !Number.isInteger(count) || count < 0) {
          throw new Error(`${where}: bad element line "${line}"`);
        }
        elements.push({ name: w[1], count, props: [] });
        break;
      }
      case 'property': {
        const el = elements[elements.length - 1];
        if (!el) throw new Error(`${where}: property before any element`);
        if (w[1] === 'list') {
          const ct = TYPES[w[2]], it = TYPES[w[3]];
          if (!ct || !it || w.length < 5) throw new Error(`${where}: bad list property "${line}"`);
          el.props.push({ name: w[4], list: true, countType: ct, type: it });
        } else {
          const t = TYPES[w[1]];
          if (!t || w.length < 3) throw new Error(`${where}: unknown property type "${w[1]}"`);
          el.props.push({ name: w[2], list: false, type: t });
        }
        break;
      }
      default:
        throw new Error(`${where}: unexpected "${w[0]}"`);
    }
  }
  if (!format) throw new Error(`${name}: PLY header has no "format" line`);
  return { format, elements, dataStart: end };
}

function parsePly(name, bytes) {
  const { format, elements, dataStart } = parseHeader(name, bytes);
  const vi = elements.findIndex((e) => e.name === 'vertex');
  if (vi < 0) throw new Error(`${name}: the PLY file has no "vertex" element`);
  const vertex = elements[vi];
  const axes = ['x', 'y', 'z'].map((a) => vertex.props.findIndex((p) => p.name === a && !p.list));
  const missing = ['x', 'y', 'z'].filter((_, k) => axes[k] < 0);
  if (missing.length) throw new Error(`${name}: the vertex element has no ${missing.join(', ')} property`);
  const n = vertex.count;
  const xyz = new Float64Array(3 * n);
  if (format === 'ascii') {
    readAsciiPly(name, bytes, dataStart, elements, vi, axes, xyz);
  } else {
    readBinaryPly(name, bytes, dataStart, elements, vi, axes, xyz, format === 'binary_little_endian');
  }
  return finish(`PLY ${format}`, xyz, n);
}

function readBinaryPly(name, bytes, start, elements, vi, axes, xyz, le) {
  const dv = new DataView(bytes.buffer, bytes.byteOffset, bytes.byteLength);
  const len = bytes.length;
  let off = start;
  const read = (t, at) => {
    switch (t) {
      case 'i8': return dv.getInt8(at);
      case 'u8': return dv.getUint8(at);
      case 'i16': return dv.getInt16(at, le);
      case 'u16': return dv.getUint16(at, le);
      case 'i32': return dv.getInt32(at, le);
      case 'u32': return dv.getUint32(at, le);
      case 'f32': return dv.getFloat32(at, le);
      default: return dv.getFloat64(at, le);
    }
  };
  const early = (el, row) => new Error(
    `${name}: the file ends early, in ${el.name} ${row + 1} of ${el.count}`);
  for (let e = 0; e <= vi; e++) {
    const el = elements[e];
    const fixed = el.props.every((p) => !p.list);
    if (fixed) {
      const stride = el.props.reduce((s, p) => s + p.type[1], 0);
      if (off + stride * el.count > len) {
        throw early(el, Math.floor((len - off) / Math.max(stride, 1)));
      }
      if (e === vi) {
        const offs = [];
        for (const a of axes) {
          let o = 0;
          for (let k = 0; k < a; k++) o += el.props[k].type[1];
          offs.push([o, el.props[a].type[0]]);
        }
        for (let i = 0; i < el.count; i++) {
          const row = off + i * stride;
          xyz[3 * i] = read(offs[0][1], row + offs[0][0]);
          xyz[3 * i + 1] = read(offs[1][1], row + offs[1][0]);
          xyz[3 * i + 2] = read(offs[2][1], row + offs[2][0]);
        }
      }
      off += stride * el.count;
    } else {
      for (let i = 0; i < el.count; i++) {
        for (let k = 0; k < el.props.length; k++) {
          const p = el.props[k];
          if (p.list) {
            if (off + p.countType[1] > len) throw early(el, i);
            const c = read(p.countType[0], off);
            off += p.countType[1];
            if (!(c >= 0)) throw new Error(`${name}: negative list length in ${el.name} ${i + 1}`);
            off += c * p.type[1];
            if (off > len) throw early(el, i);
          } else {
            if (off + p.type[1] > len) throw early(el, i);
            if (e === vi) {
              const a = axes.indexOf(k);
              if (a >= 0) xyz[3 * i + a] = read(p.type[0], off);
            }
            off += p.type[1];
          }
        }
      }
    }
  }
}

/** A tokenizer over ASCII bytes: whitespace-separated tokens, with their line numbers. */
class Tokens {
  constructor(bytes, at) {
    this.b = bytes;
    this.at = at;
    this.line = 0;
    this.decoder = new TextDecoder('latin1');
  }
  next() {
    const b = this.b;
    let i = this.at;
    while (i < b.length && (b[i] === 0x20 || b[i] === 0x09 || b[i] === 0x0a || b[i] === 0x0d)) {
      if (b[i] === 0x0a) this.line++;
      i++;
    }
    if (i >= b.length) { this.at = i; return null; }
    const s = i;
    while (i < b.length && b[i] > 0x20) i++;
    this.at = i;
    // Fast path for short tokens: build the string from char codes.
    if (i - s <= 32) {
      let t = '';
      for (let k = s; k < i; k++) t += String.fromCharCode(b[k]);
      return t;
    }
    return this.decoder.decode(b.subarray(s, i));
  }
}

function readAsciiPly(name, bytes, start, elements, vi, axes, xyz) {
  const tk = new Tokens(bytes, start);
  // Line numbers in messages count from the first data line after the header.
  let headerLines = 0;
  for (let i = 0; i < start; i++) if (bytes[i] === 0x0a) headerLines++;
  const need = (el, row) => {
    const t = tk.next();
    if (t === null) throw new Error(`${name}: the file ends early, in ${el.name} ${row + 1} of ${el.count}`);
    return t;
  };
  for (let e = 0; e <= vi; e++) {
    const el = elements[e];
    for (let i = 0; i < el.count; i++) {
      for (let k = 0; k < el.props.length; k++) {
        const p = el.props[k];
        if (p.list) {
          const c = Number(need(el, i));
          if (!Number.isInteger(c) || c < 0) {
            throw new Error(`${name}: line ${headerLines + tk.line + 1}: bad list length in ${el.name} ${i + 1}`);
          }
          for (let j = 0; j < c; j++) need(el, i);
        } else {
          const t = need(el, i);
          if (e === vi) {
            const a = axes.indexOf(k);
            if (a >= 0) {
              const v = asciiValue(t, p.type[0]);
              if (v === undefined) {
                throw new Error(`${name}: line ${headerLines + tk.line + 1}: "${t}" is not a valid ${p.name} value`);
              }
              xyz[3 * i + a] = v;
            }
          }
        }
      }
    }
  }
}

const DECIMAL = /^[+-]?(\d+\.?\d*|\.\d+)([eE][+-]?\d+)?$/;
const SPECIAL = /^[+-]?(nan|inf|infinity)$/i;

/**
 * The value of an ASCII token of a property of type `t`, or undefined when it is not a number.
 * As pitsil-io: the token is parsed as a correctly rounded double (Rust's f64 grammar), then a
 * `float` property keeps its float32 rounding of that double; integer types keep the double.
 */
export function asciiValue(tok, t) {
  let d;
  if (DECIMAL.test(tok)) d = Number(tok);
  else if (SPECIAL.test(tok)) {
    const low = tok.toLowerCase();
    d = low.includes('nan') ? NaN : low.startsWith('-') ? -Infinity : Infinity;
  } else return undefined;
  return t === 'f32' ? Math.fround(d) : d;
}

// ---------------------------------------------------------------- XYZ

/**
 * XYZ: one point per line, the first three columns are x y z (separated by spaces, tabs,
 * commas or semicolons); more columns are ignored. Empty lines and lines starting with "#" or
 * "//" are skipped, and so is a first line that is not numeric (a column header).
 */
function parseXyz(name, bytes) {
  const text = new TextDecoder('latin1').decode(bytes);
  let cap = 1024;
  let xyz = new Float64Array(3 * cap);
  let n = 0;
  let seenData = false;
  let ln = 0;
  let pos = 0;
  while (pos <= text.length) {
    let nl = text.indexOf('\n', pos);
    if (nl < 0) nl = text.length;
    const line = text.slice(pos, nl).trim();
    pos = nl + 1;
    ln++;
    if (line === '' || line.startsWith('#') || line.startsWith('//')) continue;
    const w = line.split(/[\s,;]+/);
    const v = [];
    for (let k = 0; k < 3 && k < w.length; k++) v.push(asciiValue(w[k], 'f64'));
    if (v.length < 3 || v.some((x) => x === undefined)) {
      if (!seenData && v.some((x) => x === undefined)) { seenData = true; continue; }
      throw new Error(`${name}: line ${ln}: expected three numbers x y z, got "${line.slice(0, 60)}"`);
    }
    seenData = true;
    if (n === cap) {
      cap *= 2;
      const g = new Float64Array(3 * cap);
      g.set(xyz);
      xyz = g;
    }
    xyz[3 * n] = v[0]; xyz[3 * n + 1] = v[1]; xyz[3 * n + 2] = v[2];
    n++;
  }
  if (n === 0) throw new Error(`${name}: no points found`);
  return finish('XYZ', xyz.slice(0, 3 * n), n);
}

/** A binary little-endian PLY (double x y z) of the given points: the result download. */
export function writePly(positions, indices, comment) {
  const head = `ply\nformat binary_little_endian 1.0\ncomment ${comment}\n` +
    `element vertex ${indices.length}\nproperty double x\nproperty double y\nproperty double z\nend_header\n`;
  const h = new TextEncoder().encode(head);
  const out = new Uint8Array(h.length + 24 * indices.length);
  out.set(h);
  const dv = new DataView(out.buffer, h.length);
  for (let k = 0; k < indices.length; k++) {
    const i = indices[k];
    dv.setFloat64(24 * k, positions[3 * i], true);
    dv.setFloat64(24 * k + 8, positions[3 * i + 1], true);
    dv.setFloat64(24 * k + 16, positions[3 * i + 2], true);
  }
  return out;
}
