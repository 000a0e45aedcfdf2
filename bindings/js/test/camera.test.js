// cameraStokes() and decodeGrayPng() (spec Appendix E): expected values from the measurement model (E-6)
// and the demosaicing rule's exactness on a constant field (E.4), never from polvis-c. The corpus camera
// cases (corpus.test.js) check the plots against the frozen PNGs and byte for byte against polvis-c.
import test from 'node:test';
import assert from 'node:assert/strict';
import { deflateSync } from 'node:zlib';
import * as polvis from '../src/index.js';
import { decodeGrayPng } from '../src/png.js';

const SENSOR = [[90, 45], [135, 0]]; // (E-1): [y & 1][x & 1]
const CS = { 0: [1, 0], 45: [0, 1], 90: [-1, 0], 135: [0, -1] };
const I = (s, t) => 0.5 * (s[0] + s[1] * CS[t][0] + s[2] * CS[t][1]); // (E-6), exact cos/sin
const q16 = (v) => Math.max(0, Math.min(65535, Math.floor(v * 65535 + 0.5)));

function mosaic(w, h, s) {
  const codes = new Uint16Array(w * h);
  for (let y = 0; y < h; y++) for (let x = 0; x < w; x++) codes[y * w + x] = q16(I(s, SENSOR[y & 1][x & 1]));
  return { width: w, height: h, depth: 16, codes };
}

test('camera: a constant field is recovered everywhere to the quantisation (E.4, E-8)', () => {
  const s = [0.8, 0.2, -0.1];
  const st = polvis.cameraStokes({ mosaic: 'sony-mono', exposures: [mosaic(6, 4, s)] });
  assert.deepEqual(st.names, ['S0', 'S1', 'S2']);
  assert.equal(st.saturated, 0);
  for (let p = 0; p < 24; p++)
    for (let k = 0; k < 3; k++) assert.ok(Math.abs(st.values[3 * p + k] - s[k]) <= 1.5 / 65535, `pixel ${p} S${k}`);
  const rgba = polvis.reduce(st.values, { width: 6, height: 4, layout: st.names }).render({ mode: 'dop' });
  assert.equal(rgba.length, 6 * 4 * 4);
});

test('camera: a four-angle stack is (E-8) exactly; a full-scale code is saturated (E.5)', () => {
  const s = [0.5, 0.125, -0.25], w = 2, h = 1;
  const exposures = [0, 45, 90, 135].map((t) => ({ width: w, height: h, depth: 8,
    codes: Uint8Array.of(Math.round(I(s, t) * 255), t === 90 ? 255 : Math.round(I(s, t) * 255)) }));
  const st = polvis.cameraStokes({ angles: [0, 45, 90, 135], exposures });
  const c = [0, 45, 90, 135].map((t) => Math.round(I(s, t) * 255) / 255);
  assert.equal(st.values[0], Math.fround(0.5 * c[0] + 0.5 * c[1] + 0.5 * c[2] + 0.5 * c[3]));
  assert.equal(st.values[1], Math.fround(c[0] - c[2]));
  assert.equal(st.values[2], Math.fround(c[1] - c[3]));
  assert.ok(Number.isNaN(st.values[3]) && Number.isNaN(st.values[4]) && Number.isNaN(st.values[5]));
  assert.equal(st.saturated, 1);
});

test('camera: bad data throw PolvisError (E.3: a code above 2^bits - 1; exposures that differ)', () => {
  const m = mosaic(4, 4, [0.9, 0.1, 0.1]);
  assert.throws(() => polvis.cameraStokes({ mosaic: 'sony-mono', bits: 12, exposures: [m] }),
                (e) => e instanceof polvis.PolvisError && e.result === 'POLVIS_ERR_BAD_PARAM');
  const small = mosaic(2, 2, [0.5, 0, 0]);
  assert.throws(() => polvis.cameraStokes({ angles: [0, 60, 120], exposures: [m, m, small] }), polvis.PolvisError);
  assert.throws(() => polvis.cameraStokes({ mosaic: 'sony-rgb', exposures: [small] }), polvis.PolvisError);
});

function grayPng(w, h, depth, codes, filter) {
  const crcT = Array.from({ length: 256 }, (_, n) => { let c = n; for (let k = 0; k < 8; k++) c = c & 1 ? 0xedb88320 ^ (c >>> 1) : c >>> 1; return c >>> 0; });
  const crc = (b) => { let c = 0xffffffff; for (const x of b) c = crcT[(c ^ x) & 0xff] ^ (c >>> 8); return (c ^ 0xffffffff) >>> 0; };
  const chunk = (t, d) => { const o = Buffer.alloc(12 + d.length); o.writeUInt32BE(d.length, 0); o.write(t, 4, 'latin1'); Buffer.from(d).copy(o, 8); o.writeUInt32BE(crc(o.subarray(4, 8 + d.length)), 8 + d.length); return o; };
  const bpp = depth / 8, stride = w * bpp, raw = Buffer.alloc(h * (stride + 1));
  for (let y = 0; y < h; y++) {
    raw[y * (stride + 1)] = filter;
    const line = Buffer.alloc(stride);
    for (let x = 0; x < w; x++) depth === 16 ? line.writeUInt16BE(codes[y * w + x], 2 * x) : (line[x] = codes[y * w + x]);
    for (let i = 0; i < stride; i++) raw[y * (stride + 1) + 1 + i] = filter === 1 ? (line[i] - (i >= bpp ? line[i - bpp] : 0)) & 255 : line[i];
  }
  const ihdr = Buffer.alloc(13); ihdr.writeUInt32BE(w, 0); ihdr.writeUInt32BE(h, 4); ihdr[8] = depth;
  return Buffer.concat([Buffer.from([0x89, 0x50, 0x4e, 0x47, 0x0d, 0x0a, 0x1a, 0x0a]), chunk('IHDR', ihdr),
                        chunk('IDAT', deflateSync(raw)), chunk('IEND', Buffer.alloc(0))]);
}

test('camera: decodeGrayPng reads 8- and 16-bit greyscale (filters 0 and 1) and refuses RGB', () => {
  const codes = Uint16Array.from({ length: 15 }, (_, i) => i * 4000);
  for (const filter of [0, 1]) {
    const g = decodeGrayPng(grayPng(5, 3, 16, codes, filter));
    assert.deepEqual([g.width, g.height, g.depth], [5, 3, 16]);
    assert.deepEqual(Array.from(g.codes), Array.from(codes));
  }
  const c8 = Uint8Array.from({ length: 6 }, (_, i) => i * 40);
  assert.deepEqual(Array.from(decodeGrayPng(grayPng(3, 2, 8, c8, 1)).codes), Array.from(c8));
  const rgb = grayPng(1, 1, 8, [0], 0); rgb[8 + 8 + 9] = 2; // colour type 2 (CRC now wrong too)
  assert.throws(() => decodeGrayPng(rgb), RangeError);
  assert.throws(() => decodeGrayPng(Buffer.from('not a png')), /not a PNG/);
});
