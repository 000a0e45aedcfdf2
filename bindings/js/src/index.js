// polvis - the standardised polarisation visualisation (polvis spec 1.1) for JavaScript.
//
// Every number comes from libpolvis compiled to WebAssembly (polvis.wasm, built by `make wasm` from the
// same C sources as polvis-c), so the RGBA bytes equal polvis-c's PNG pixels. The module loads
// polvis.wasm once, with a top-level await: in Node from the file next to this package (or
// $POLVIS_WASM), in a browser with fetch() relative to this module.
//
// SPDX-License-Identifier: MIT

/**
 * Mode names in the library's order (POLVIS_MODE_* = index + 1): the five modes of spec R10 and the
 * Stokes component plots s1, s2, s3 of spec 1.1 (section 17).
 */
export const MODES = Object.freeze(['dop', 'top', 'plane', 'chirality', 'sanity', 's1', 's2', 's3']);
/** The component plots of spec 1.1 (section 17); render({mode, raw: true}) plots k*Sj instead of Sj/S0. */
export const COMPONENT_MODES = Object.freeze(['s1', 's2', 's3']);
/** The filters of spec 1.1 (section 16), as polariser() takes them ('linear:DEG' with any finite DEG). */
export const FILTERS = Object.freeze(['linear:DEG', 'circular:right', 'circular:left', 'none']);
/** The spread plots of spec 1.1 (section 19.4), as spreadPlot() takes them. */
export const SPREAD_PLOTS = Object.freeze(['dop-spread', 'aolp-spread']);
/** Composition names of spec R11 (POLVIS_OVERLAY_* = index). */
export const OVERLAYS = Object.freeze(['none', 'direct', 'luminance']);
/** Sanity causes of spec R12 (POLVIS_SANITY_* = index), in increasing priority. */
export const SANITY_CAUSES = Object.freeze(['clean', 'dop', 's0-zero', 's0-negative', 'nonfinite']);
/** Layout kinds of spec R3 (POLVIS_LAYOUT_* = index + 1). */
export const LAYOUTS = Object.freeze(['mono', 'rgb', 'xyz', 'spectral', 'generic']);
/** The grey under the overlay keys (as polvis-c draws them): a pixel luminance Y = 0.5 at k = 1. */
export const KEY_GREY = 0.5;
/** polvis-c's default limit on the pixels of one image (--max-pixels). */
export const DEFAULT_MAX_PIXELS = 268435456;

const REDUCED_STRIDE = 5;
const SAMPLE = { half: 1, float: 2, double: 3, uint: 4 };
const ERR_INVALID_ARGUMENT = 1;
const ERR_OUT_OF_MEMORY = 2;
const ERR_BAD_PARAM = 3;
const RENDER_RAW = 1; // POLVIS_RENDER_RAW
const FILTER = { none: 0, linear: 1, 'circular:right': 2, 'circular:left': 3 }; // POLVIS_FILTER_*
const MAX_SWEEP = 360;
const GLYPH_CELL = 16, GLYPH_LINE_WIDTH = 1; // polvis-c's --cell and --line-width defaults

// ---- Loading polvis.wasm -------------------------------------------------------------------------------
const isNode = typeof process !== 'undefined' && !!(process.versions && process.versions.node);

async function wasmBytes() {
  // a host may hand the bytes over (a bundle, a worker made from a Blob): globalThis.POLVIS_WASM_BYTES
  if (globalThis.POLVIS_WASM_BYTES) return globalThis.POLVIS_WASM_BYTES;
  const url = new URL('../polvis.wasm', import.meta.url);
  if (isNode) {
    const { readFile } = await import('node:fs/promises');
    const path = process.env.POLVIS_WASM;
    try {
      return await readFile(path || url);
    } catch (e) {
      throw new Error(`polvis: cannot read ${path || url.pathname} (${e.code || e.message}); ` +
                      'build it with `make wasm` in the polvis repository, or set POLVIS_WASM');
    }
  }
  const r = await fetch(url);
  if (!r.ok) throw new Error(`polvis: cannot fetch ${url} (HTTP ${r.status})`);
  return new Uint8Array(await r.arrayBuffer());
}

// polvis.wasm is built for wasm32-wasi but reads and writes no file: its few WASI imports (pulled in by
// the C library) are answered with ENOSYS, and fd_prestat_get with EBADF (no preopened directory), so
// no WASI implementation is needed, in Node or a browser.
function wasiStubs(module) {
  const stubs = {};
  for (const imp of WebAssembly.Module.imports(module)) {
    if (imp.kind !== 'function') continue;
    (stubs[imp.module] ??= {})[imp.name] = imp.name === 'proc_exit'
      ? (code) => { throw new Error(`polvis.wasm: exit(${code})`); }
      : imp.name === 'fd_prestat_get' ? () => 8 /* EBADF */ : () => 52; // ENOSYS
  }
  return stubs;
}

const wasmModule = await WebAssembly.compile(await wasmBytes());
const instance = await WebAssembly.instantiate(wasmModule, wasiStubs(wasmModule));
/** The raw exports of polvis.wasm (every public polvis_* call, pw_* glue). For experts. */
export const wasm = instance.exports;
wasm._initialize();
const memory = wasm.memory;

const u8 = () => new Uint8Array(memory.buffer);
const dv = () => new DataView(memory.buffer);
const enc = new TextEncoder();
const dec = new TextDecoder();

function malloc(n) {
  const p = wasm.pw_malloc(n);
  if (!p) throw new PolvisError(ERR_OUT_OF_MEMORY, `cannot allocate ${n} bytes in polvis.wasm`);
  return p;
}

function cstr(ptr) {
  if (!ptr) return null;
  const m = u8();
  let e = ptr;
  while (m[e]) e++;
  return dec.decode(m.subarray(ptr, e));
}

// A scope of wasm allocations freed together.
class Scope {
  constructor() { this.ptrs = []; }
  alloc(n) { const p = malloc(n); this.ptrs.push(p); return p; }
  str(s) {
    if (s === null || s === undefined) return 0;
    const b = enc.encode(String(s));
    const p = this.alloc(b.length + 1);
    u8().set(b, p);
    u8()[p + b.length] = 0;
    return p;
  }
  bytes(b) {
    const p = this.alloc(b.byteLength);
    u8().set(new Uint8Array(b.buffer, b.byteOffset, b.byteLength), p);
    return p;
  }
  free() { for (const p of this.ptrs) wasm.pw_free(p); this.ptrs = []; }
}

function takeJson(ptr) {
  if (!ptr) throw new PolvisError(ERR_OUT_OF_MEMORY, 'out of memory in polvis.wasm');
  try { return JSON.parse(cstr(ptr)); } finally { wasm.pw_free(ptr); }
}

// ---- Errors --------------------------------------------------------------------------------------------
/**
 * An error reported by libpolvis: `code` (the numeric polvis_result), `result` (its name, e.g.
 * "POLVIS_ERR_MISSING_CHANNEL"), `resultMessage` (the library's sentence for it) and `detail` (the
 * one-line explanation naming the channel or layer, or ""). `message` joins them as the Python binding
 * does: "context: sentence: detail (NAME)".
 */
export class PolvisError extends Error {
  constructor(code, detail = '', context = '') {
    const result = cstr(wasm.polvis_result_name(code)) || 'POLVIS_ERR_UNKNOWN';
    const resultMessage = cstr(wasm.polvis_result_message(code)) || '';
    super(`${[context, resultMessage, detail].filter(Boolean).join(': ')} (${result})`);
    this.name = 'PolvisError';
    this.code = code;
    this.result = result;
    this.resultMessage = resultMessage;
    this.detail = detail;
    this.context = context;
  }
}

/**
 * An OpenEXR file that cannot be read (not an EXR, corrupt, deep, subsampled, too large). `status` is
 * the exit status polvis-c gives it (2 input error, 5 out of memory); `message` is polvis-c's cause.
 */
export class ExrError extends Error {
  constructor(status, message) {
    super(message);
    this.name = 'ExrError';
    this.status = status;
  }
}

function check(code, detail = '', context = '') {
  if (code !== 0) throw new PolvisError(code, detail, context);
}

function badParam(detail) { return new PolvisError(ERR_BAD_PARAM, detail); }
function badArg(detail) { return new PolvisError(ERR_INVALID_ARGUMENT, detail); }

// ---- Versions ------------------------------------------------------------------------------------------
/** The library version inside polvis.wasm, e.g. "0.1.0". */
export const libraryVersion = cstr(wasm.polvis_version_string());
/** The specification version it implements, e.g. "1.1". */
export const specVersion = cstr(wasm.polvis_spec_version_string());

// ---- Names ---------------------------------------------------------------------------------------------
function choice(value, what, list) {
  const i = list.indexOf(value);
  if (typeof value !== 'string' || i < 0)
    throw badParam(`unknown ${what} ${JSON.stringify(value)} (one of ${list.join(', ')})`);
  return i;
}
const modeValue = (m) => choice(m, 'mode', MODES) + 1;
const overlayValue = (o) => choice(o, 'overlay', OVERLAYS);

function rawValue(raw, mode) {
  if (raw === undefined || raw === null || raw === false) return 0;
  if (raw !== true) throw badParam(`raw must be true or false; got ${JSON.stringify(raw)}`);
  if (!COMPONENT_MODES.includes(mode)) throw badParam(`raw needs mode s1, s2 or s3; got mode ${JSON.stringify(mode)}`);
  return RENDER_RAW;
}

// 'linear:DEG' | 'circular:right' | 'circular:left' | 'none' | 'sweep:N' -> {filter, angle, sweep}
const NUMBER_RE = /^[+-]?(?:[0-9]+(?:\.[0-9]*)?|\.[0-9]+)(?:[eE][+-]?[0-9]+)?$/;
function filterValue(spec) {
  if (typeof spec !== 'string')
    throw badParam(`filter must be a string such as 'linear:45' or 'circular:right'; got ${JSON.stringify(spec)}`);
  if (spec === 'none' || spec === 'circular:right' || spec === 'circular:left')
    return { filter: FILTER[spec], angle: 0, sweep: 0 };
  let m = /^linear:(.*)$/.exec(spec);
  if (m && NUMBER_RE.test(m[1]) && Number.isFinite(Number(m[1])))
    return { filter: FILTER.linear, angle: Number(m[1]), sweep: 0 };
  m = /^sweep:([0-9]+)$/.exec(spec);
  if (m && Number(m[1]) >= 1 && Number(m[1]) <= MAX_SWEEP)
    return { filter: FILTER.linear, angle: 0, sweep: Number(m[1]) };
  throw badParam(`unknown filter ${JSON.stringify(spec)} (linear:DEG, circular:right, circular:left, none, ` +
                 `sweep:N with N in 1..${MAX_SWEEP})`);
}

// The smallest explicit exposure: DBL_MIN. polvis-c refuses every subnormal --exposure (spec 9.5 and
// Appendix D), and so do the Python binding and this one.
const EXPOSURE_MIN = 2.2250738585072014e-308;

function exposureValue(k) {
  if (k === undefined || k === null) return 1;
  if (k === 'auto') return 'auto';
  if (typeof k !== 'number' || !Number.isFinite(k) || !(k > 0))
    throw badParam(`exposure must be a finite number > 0 or 'auto'; got ${JSON.stringify(k)}`);
  if (k < EXPOSURE_MIN)
    throw badParam(`exposure ${k} is subnormal: polvis-c refuses it, and so does the binding (the smallest ` +
                   `exposure is ${EXPOSURE_MIN})`);
  return k;
}

// Spec 3.8: a wavelength in nm as the suffix that parses back to the same femtometres ('550,500000nm').
function wavelengthSuffix(nm) {
  const x = Number(nm) * 1e6;
  let fm = Math.floor(x);
  if (x - fm >= 0.5) fm += 1;
  const big = BigInt(fm);
  return `${big / 1000000n},${String(big % 1000000n).padStart(6, '0')}nm`;
}

// ---- Inputs -> channel names and planes ----------------------------------------------------------------
// A source is {names, width, height, planes: [{data, offset, step}]} where plane i of pixel (x, y) is
// data[offset + (y * width + x) * step], plus handedness/chromaticities an EXR brings.
function sampleType(data, what) {
  if (data instanceof Float32Array) return SAMPLE.float;
  if (data instanceof Float64Array) return SAMPLE.double;
  if (data instanceof Uint32Array) return SAMPLE.uint;
  throw new TypeError(`polvis: ${what} must be a Float32Array, Float64Array or Uint32Array`);
}

function dims(opts) {
  const { width, height } = opts;
  for (const [k, v] of [['width', width], ['height', height]])
    if (!Number.isInteger(v) || v < 1 || v > 0xffffffff) throw badArg(`${k} must be an integer >= 1; got ${v}`);
  return [width, height];
}

function fromArray(stokes, opts) {
  const [width, height] = dims(opts);
  const px = width * height;
  let layout = opts.layout;
  let names;
  if (Array.isArray(layout)) {
    names = layout.map(String);
  } else {
    const n = stokes.length / px;
    if (!Number.isInteger(n) || n % 4 !== 0 || n === 0)
      throw badArg(`the Stokes array holds ${stokes.length} values: not width x height x C x 4 ` +
                   `(${width} x ${height})`);
    const c = n / 4;
    if (layout === undefined || layout === null) {
      if (c !== 1) throw badArg(`an array of ${c} channels per pixel needs layout= (a kind or the channel names)`);
      layout = 'mono';
    }
    choice(layout, 'layout', LAYOUTS);
    let suffixes;
    if (layout === 'mono') {
      if (c !== 1) throw badArg(`layout 'mono' needs 4 values per pixel; got ${n}`);
      suffixes = null;
    } else if (layout === 'rgb' || layout === 'xyz') {
      if (c !== 3) throw badArg(`layout '${layout}' needs 12 values per pixel (3 channels x 4); got ${n}`);
      suffixes = layout === 'rgb' ? ['R', 'G', 'B'] : ['X', 'Y', 'Z'];
    } else if (layout === 'spectral') {
      const wl = opts.wavelengths;
      if (!wl || wl.length !== c) throw badArg(`layout 'spectral' needs wavelengths= (${c} values in nm)`);
      for (const w of wl) if (!Number.isFinite(w) || !(w > 0)) throw badArg('wavelengths must be finite and > 0 nm');
      suffixes = Array.from(wl, wavelengthSuffix);
    } else {
      if (opts.channels) {
        if (opts.channels.length !== c) throw badArg(`channels= must list ${c} suffixes`);
        suffixes = opts.channels.map(String);
      } else {
        const w = String(c - 1).length;
        suffixes = Array.from({ length: c }, (_, i) => 'C' + String(i).padStart(w, '0'));
      }
    }
    // values of a pixel are [channel][component] (C x 4), as a (H, W, C, 4) array
    names = new Array(n);
    for (let k = 0; k < 4; k++)
      for (let i = 0; i < c; i++) names[i * 4 + k] = suffixes ? `S${k}.${suffixes[i]}` : `S${k}`;
  }
  const step = names.length;
  if (stokes.length !== px * step)
    throw badArg(`the Stokes array holds ${stokes.length} values, not ${width} x ${height} x ${step}`);
  const type = sampleType(stokes, 'the Stokes array');
  return { names, width, height, interleaved: { data: stokes, type, step } };
}

function fromChannels(src, opts) {
  const width = src.width ?? opts.width, height = src.height ?? opts.height;
  dims({ width, height });
  const names = [], planes = [];
  for (const ch of src.channels) {
    names.push(String(ch.name));
    if (ch.data) {
      if (ch.data.length !== width * height)
        throw badArg(`channel ${ch.name} holds ${ch.data.length} values, not ${width} x ${height}`);
      // a half channel of openExr() also keeps its 16-bit samples: half the bytes to copy, same values
      if (ch.halfBits && ch.halfBits.length === ch.data.length) planes.push({ data: ch.halfBits, type: SAMPLE.half });
      else planes.push({ data: ch.data, type: sampleType(ch.data, `channel ${ch.name}`) });
    } else {
      planes.push(null);
    }
  }
  return { names, width, height, planes, handedness: src.handedness, chromaticities: src.chromaticities };
}

function source(stokes, opts) {
  if (stokes && Array.isArray(stokes.channels)) return fromChannels(stokes, opts);
  if (ArrayBuffer.isView(stokes)) return fromArray(stokes, opts);
  throw new TypeError('polvis: stokes must be a Float32Array/Float64Array (with width, height, layout) ' +
                      'or an object with channels (the result of openExr)');
}

// ---- Layout ------------------------------------------------------------------------------------------
function reductionArgs(opts) {
  let { channel, band, reduction } = opts;
  if (typeof reduction === 'string' && reduction !== 'mean') {
    const m = /^channel:(.+)$/.exec(reduction), b = /^band:(.+)-(.+)nm$/.exec(reduction);
    if (m) channel = m[1];
    else if (b) band = [Number(b[1]), Number(b[2])];
    else throw badParam(`unknown reduction ${JSON.stringify(reduction)} (mean, channel:NAME, band:A-Bnm)`);
  }
  if (channel !== undefined && channel !== null && band !== undefined && band !== null)
    throw badParam('channel and band exclude each other');
  if (channel !== undefined && channel !== null) return { reduction: 1, channel: String(channel), band: [0, 0] };
  if (band !== undefined && band !== null) {
    if (typeof band === 'string') {
      const b = /^\s*([^-]+)\s*-\s*(.+)$/.exec(band);
      if (!b) throw badParam(`band must be "A-B" (nm); got ${JSON.stringify(band)}`);
      band = [Number(b[1]), Number(b[2])];
    }
    if (band.length !== 2) throw badParam('band must be [min, max] in nm');
    return { reduction: 2, channel: null, band: [Number(band[0]), Number(band[1])] };
  }
  return { reduction: 0, channel: null, band: [0, 0] };
}

function createLayout(scope, names, opts, handedness, chromaticities) {
  const r = reductionArgs(opts);
  const arr = scope.alloc(4 * names.length + 4);
  const ptrs = names.map((n) => scope.str(n));
  for (let i = 0; i < ptrs.length; i++) dv().setUint32(arr + 4 * i, ptrs[i], true);
  let chroma = 0;
  if (chromaticities) {
    if (chromaticities.length !== 8) throw badParam('chromaticities must be 8 numbers');
    chroma = scope.alloc(32);
    const v = dv();
    for (let i = 0; i < 8; i++) v.setFloat32(chroma + 4 * i, chromaticities[i], true);
  }
  const out = scope.alloc(4), detail = scope.alloc(512);
  u8()[detail] = 0;
  const code = wasm.pw_layout_create(arr, names.length, r.reduction, scope.str(opts.layer ?? null),
                                     scope.str(r.channel), r.band[0], r.band[1],
                                     scope.str(handedness ?? null), chroma, out, detail, 512);
  check(code, cstr(detail));
  const layout = dv().getUint32(out, true);
  const info = takeJson(wasm.pw_layout_json(layout));
  return { ptr: layout, info };
}

// ---- Reduced images -------------------------------------------------------------------------------------
const registry = typeof FinalizationRegistry === 'function'
  ? new FinalizationRegistry((ptrs) => { for (const p of ptrs) if (p) wasm.pw_free(p); }) : null;

/**
 * The reduced Stokes vectors (spec R5, with the handedness sign) and sanity causes of an image, held in
 * polvis.wasm: render it in any mode, composition and exposure without reducing again. Made by
 * reduce(); call free() when done (a finalizer frees it otherwise).
 */
export class Reduced {
  constructor(width, height, reducedPtr, causesPtr, layout, filterSource = null) {
    this.width = width;
    this.height = height;
    /** What the library found: kind, layer, channels (suffix, wavelength, weights), handedness, reduction. */
    this.layout = layout;
    /** The recorded reduction text (spec R5), e.g. "mean", "channel:G", "band:500-600nm". */
    this.reduction = layout.reduction;
    this._reduced = reducedPtr;
    this._causes = causesPtr;
    this._token = {};
    this._exposure = undefined;
    // the source planes and layout options, for the filter images (spec 16: per channel, not reduced)
    this._filterSource = filterSource;
    registry?.register(this, [reducedPtr, causesPtr], this._token);
  }

  _live() {
    if (!this._reduced) throw badArg('this Reduced image has been freed');
  }

  /** Frees the wasm memory (idempotent). */
  free() {
    if (!this._reduced) return;
    registry?.unregister(this._token);
    wasm.pw_free(this._reduced);
    wasm.pw_free(this._causes);
    this._reduced = this._causes = 0;
    this._filterSource = null;
  }

  /** k of spec R8 (0.18 / geometric mean of Y over the pixels with finite Y > 0; 1 when none). */
  autoExposure() {
    this._live();
    if (this._exposure === undefined) {
      const s = new Scope();
      try {
        const k = s.alloc(8);
        check(wasm.pw_auto_exposure(this._reduced, this.width * this.height, k));
        this._exposure = dv().getFloat64(k, true);
      } finally { s.free(); }
    }
    return this._exposure;
  }

  /** Pixels per sanity cause (spec R12): {clean, dop, 's0-zero', 's0-negative', nonfinite}. */
  sanityCounts() {
    this._live();
    const c = u8().subarray(this._causes, this._causes + this.width * this.height);
    const n = [0, 0, 0, 0, 0];
    for (let i = 0; i < c.length; i++) n[c[i]]++;
    return Object.fromEntries(SANITY_CAUSES.map((name, i) => [name, n[i]]));
  }

  /**
   * RGBA bytes (width * height * 4, alpha 255, rows top to bottom) of one plot: the pixels polvis-c
   * writes for --mode, --overlay, --exposure (a number > 0 or 'auto'). For a canvas:
   * new ImageData(new Uint8ClampedArray(rgba.buffer), width, height).
   */
  render({ mode = 'dop', overlay = 'none', exposure = 1, raw = false } = {}) {
    this._live();
    const m = modeValue(mode), o = overlayValue(overlay), flags = rawValue(raw, mode);
    let k = exposureValue(exposure);
    if (k === 'auto') k = this.autoExposure();
    const n = this.width * this.height;
    const s = new Scope();
    try {
      const rgba = s.alloc(4 * n);
      check(wasm.pw_shade_rgba(m, o, k, flags, this._reduced, this._causes, this.width, this.height, rgba, 0));
      return u8().slice(rgba, rgba + 4 * n);
    } finally { s.free(); }
  }

  /**
   * RGBA bytes of the image seen through an ideal filter (spec 1.1, section 16), computed per channel
   * from the image's Stokes channels (not the reduced vectors): filter 'linear:DEG' (DEG degrees
   * counter-clockwise from image right, y up), 'circular:right', 'circular:left', 'none' (the intensity
   * image, S0) or 'sweep:N' (N = 1..360 linear tiles at j*180/N degrees side by side: N * width pixels
   * wide, spec 16.8). exposure: a number > 0 or 'auto' (the k of the plots, spec 9.5). The pixels of
   * polvis-c --mode polariser / intensity.
   */
  polariser({ filter = 'linear:0', exposure = 1 } = {}) {
    this._live();
    if (!this._filterSource) throw badArg('this Reduced image was made without its source channels');
    const f = filterValue(filter);
    let k = exposureValue(exposure);
    if (k === 'auto') k = this.autoExposure();
    const { src, opts, handedness, chromaticities } = this._filterSource;
    const { width, height } = this;
    const n = width * height;
    const s = new Scope();
    let layout = 0;
    try {
      const L = createLayout(s, src.names, opts, handedness, chromaticities);
      layout = L.ptr;
      const planes = bindPlanes(s, src, L.info);
      const rgba = s.alloc(4 * n);
      const tile = (angle) => {
        check(wasm.pw_filter_rgba(layout, f.filter, angle, k, planes, src.names.length, width, height, rgba));
        return u8().slice(rgba, rgba + 4 * n);
      };
      if (!f.sweep) return tile(f.angle);
      const N = f.sweep, out = new Uint8Array(4 * n * N), row = 4 * width;
      for (let j = 0; j < N; j++) {
        const t = tile((j * 180) / N);
        for (let y = 0; y < height; y++) out.set(t.subarray(y * row, (y + 1) * row), (y * N + j) * row);
      }
      return out;
    } finally {
      if (layout) wasm.polvis_layout_destroy(layout);
      s.free();
    }
  }

  /**
   * The wavelength spread of every pixel (spec 1.1, 19.2-19.3), computed from the image's Stokes
   * channels with the reduction weights: {width, height, dop, aolp} (Float64Arrays; dop = max - min of
   * min(DOP_i, 1) over the channels of non-zero weight, aolp in [0, 1]). 0 for a one-channel layout.
   */
  spread() {
    const out = {};
    this._spread(0, 0, 1, out);
    return { width: this.width, height: this.height, dop: out.dop, aolp: out.aolp };
  }

  /**
   * RGBA bytes of a spread plot (spec 1.1, 19.4): plot 'dop-spread' (the DOP ramp of the spread) or
   * 'aolp-spread' (the s2 ramp of -spread), overlay ('none' | 'direct' | 'luminance', over the
   * image's luminance), exposure (a number > 0 or 'auto'). The pixels of polvis-c --mode dop-spread |
   * aolp-spread.
   */
  spreadPlot({ plot = 'dop-spread', overlay = 'none', exposure = 1 } = {}) {
    const which = choice(plot, 'spread plot', SPREAD_PLOTS), o = overlayValue(overlay);
    this._live();
    let k = exposureValue(exposure);
    if (k === 'auto') k = this.autoExposure();
    return this._spread(which, o, k, null);
  }

  _spread(which, overlay, k, out) {
    this._live();
    if (!this._filterSource) throw badArg('this Reduced image was made without its source channels');
    const { src, opts, handedness, chromaticities } = this._filterSource;
    const { width, height } = this;
    const n = width * height;
    const s = new Scope();
    let layout = 0;
    try {
      const L = createLayout(s, src.names, opts, handedness, chromaticities);
      layout = L.ptr;
      const planes = bindPlanes(s, src, L.info);
      const rgba = s.alloc(4 * n), sp = out ? s.alloc(16 * n) : 0;
      check(wasm.pw_spread_rgba(layout, planes, src.names.length, this._reduced, which, overlay, k,
                                width, height, rgba, sp));
      if (out) {
        const v = new Float64Array(memory.buffer.slice(sp, sp + 16 * n));
        out.dop = new Float64Array(n);
        out.aolp = new Float64Array(n);
        for (let i = 0; i < n; i++) { out.dop[i] = v[2 * i]; out.aolp[i] = v[2 * i + 1]; }
      }
      return u8().slice(rgba, rgba + 4 * n);
    } finally {
      if (layout) wasm.polvis_layout_destroy(layout);
      s.free();
    }
  }

  /**
   * RGBA bytes of the glyph overlay (spec 1.1, section 20): one polarisation ellipse per cell of
   * cell x cell pixels (cell an integer 2..4096, default 16), stroke lineWidth pixels (finite,
   * 0 < lineWidth < cell, default 1), over the grey base at exposure (a number > 0 or 'auto').
   * The pixels of polvis-c --mode glyphs --cell N --line-width W.
   */
  glyphs({ cell = GLYPH_CELL, lineWidth = GLYPH_LINE_WIDTH, exposure = 1 } = {}) {
    this._live();
    if (!Number.isInteger(cell) || cell < 2 || cell > 4096)
      throw badParam(`cell must be an integer 2..4096; got ${JSON.stringify(cell)}`);
    if (typeof lineWidth !== 'number' || !Number.isFinite(lineWidth) || !(lineWidth > 0) || !(lineWidth < cell))
      throw badParam(`lineWidth must be a finite number > 0 and below cell (${cell}); got ${JSON.stringify(lineWidth)}`);
    let k = exposureValue(exposure);
    if (k === 'auto') k = this.autoExposure();
    const n = this.width * this.height;
    const s = new Scope();
    try {
      const rgba = s.alloc(4 * n);
      check(wasm.pw_glyphs_rgba(cell, lineWidth, k, this._reduced, this.width, this.height, rgba));
      return u8().slice(rgba, rgba + 4 * n);
    } finally { s.free(); }
  }

  /** The intensity image k * S0 per channel (spec 1.1, 16.3): polariser({filter: 'none', exposure}). */
  intensity({ exposure = 1 } = {}) {
    return this.polariser({ filter: 'none', exposure });
  }

  /** Float maps of the library's polvis_derive_maps; see derived(). */
  derived() {
    this._live();
    const n = this.width * this.height;
    const s = new Scope();
    try {
      const p = [0, 1, 2, 3, 4].map(() => s.alloc(4 * n));
      check(wasm.polvis_derive_maps(this._reduced, n, ...p));
      const f = (q) => new Float32Array(memory.buffer.slice(q, q + 4 * n));
      return {
        width: this.width, height: this.height,
        dop: f(p[0]), dolp: f(p[1]), docp: f(p[2]), aolp: f(p[3]), ellipticity: f(p[4]),
        cause: u8().slice(this._causes, this._causes + n),
        layout: this.layout, reduction: this.reduction,
      };
    } finally { s.free(); }
  }

  /**
   * One pixel (x right, y down from the top-left of the image): its reduced record S0..S3 and Y, its
   * sanity cause and the derived quantities of derived() (NaN where undefined), from the library.
   */
  pixel(x, y) {
    this._live();
    if (!Number.isInteger(x) || !Number.isInteger(y) || x < 0 || y < 0 || x >= this.width || y >= this.height)
      throw badArg(`pixel (${x}, ${y}) is outside the ${this.width} x ${this.height} image`);
    const i = y * this.width + x, rec = this._reduced + 40 * i;
    const s = new Scope();
    try {
      const p = s.alloc(20);
      check(wasm.polvis_derive_maps(rec, 1, p, p + 4, p + 8, p + 12, p + 16));
      const v = dv(), f = (k) => v.getFloat32(p + 4 * k, true), d = (k) => v.getFloat64(rec + 8 * k, true);
      return { x, y, s0: d(0), s1: d(1), s2: d(2), s3: d(3), Y: d(4),
               cause: SANITY_CAUSES[u8()[this._causes + i]],
               dop: f(0), dolp: f(1), docp: f(2), aolp: f(3), ellipticity: f(4) };
    } finally { s.free(); }
  }

  /** The reduced records as a Float64Array (width * height * 5: S0, S1, S2, S3, Y) and the causes. */
  records() {
    this._live();
    const n = this.width * this.height;
    return {
      reduced: new Float64Array(memory.buffer.slice(this._reduced, this._reduced + 40 * n)),
      causes: u8().slice(this._causes, this._causes + n),
    };
  }
}

// The polvis_plane array of a source (copied into wasm memory within `scope`) for the channels the
// layout reads.
function bindPlanes(scope, src, info) {
  const { width } = src, count = src.names.length;
  const psz = wasm.pw_plane_size();
  const planes = scope.alloc(psz * count);
  u8().fill(0, planes, planes + psz * count);
  const needed = new Set();
  for (const ch of info.channels) for (const idx of ch.inputs) if (idx >= 0) needed.add(idx);
  if (src.interleaved) {
    const { data, type, step } = src.interleaved;
    const base = scope.bytes(data);
    const es = data.BYTES_PER_ELEMENT;
    for (const i of needed) {
      const v = dv(), q = planes + psz * i;
      v.setUint32(q, base + i * es, true);
      v.setInt32(q + 4, es * step, true);
      v.setInt32(q + 8, es * step * width, true);
      v.setUint32(q + 12, type, true);
    }
  } else {
    for (const i of needed) {
      const p = src.planes[i];
      if (!p) throw new ExrError(2, `channel ${src.names[i]} has no pixel data (subsampled channels are not supported)`);
      const base = scope.bytes(p.data);
      const es = p.data.BYTES_PER_ELEMENT, v = dv(), q = planes + psz * i;
      v.setUint32(q, base, true);
      v.setInt32(q + 4, es, true);
      v.setInt32(q + 8, es * width, true);
      v.setUint32(q + 12, p.type, true);
    }
  }
  return planes;
}

/**
 * Reduces an image once (spec R1-R7): `stokes` is a Float32Array/Float64Array/Uint32Array with
 * opts {width, height, layout} (layout: 'mono' | 'rgb' | 'xyz' | 'spectral' (+ wavelengths) |
 * 'generic' (+ channels), values of a pixel ordered [channel][S0..S3]; or an array of channel names,
 * one per value of a pixel), or the result of openExr(). Options: layer, channel, band ([a, b] nm or
 * "a-b"), reduction ('mean', 'channel:G', 'band:500-600nm'), handedness ('left'|'right'; an EXR's
 * attribute otherwise), chromaticities (8 numbers). Throws PolvisError for a bad layout.
 */
export function reduce(stokes, opts = {}) {
  const src = source(stokes, opts);
  const handedness = opts.handedness ?? src.handedness ?? null;
  const chroma = opts.chromaticities ?? src.chromaticities ?? null;
  const scope = new Scope();
  let layout = 0, reducedPtr = 0, causesPtr = 0;
  try {
    const L = createLayout(scope, src.names, opts, handedness, chroma);
    layout = L.ptr;
    const { width, height } = src;
    const n = width * height, count = src.names.length;
    const planes = bindPlanes(scope, src, L.info);
    reducedPtr = malloc(40 * n);
    causesPtr = malloc(n);
    check(wasm.polvis_reduce(layout, planes, count, width, height, reducedPtr, causesPtr));
    const r = new Reduced(width, height, reducedPtr, causesPtr, L.info,
                          { src, opts: { ...opts }, handedness, chromaticities: chroma });
    reducedPtr = causesPtr = 0;
    return r;
  } finally {
    if (reducedPtr) wasm.pw_free(reducedPtr);
    if (causesPtr) wasm.pw_free(causesPtr);
    if (layout) wasm.polvis_layout_destroy(layout);
    scope.free();
  }
}

/**
 * The visualisation of a Stokes image as RGBA bytes (width * height * 4) ready for ImageData: the same
 * pixels polvis-c writes. Options: those of reduce() plus mode ('dop' | 'top' | 'plane' | 'chirality' |
 * 'sanity'), overlay ('none' | 'direct' | 'luminance') and exposure (number > 0 or 'auto'; default 1).
 */
export function visualise(stokes, opts = {}) {
  const r = reduce(stokes, opts);
  try { return r.render(opts); } finally { r.free(); }
}
export { visualise as visualize };

/**
 * The image seen through an ideal filter (spec 1.1, section 16) as RGBA bytes: takes the inputs and
 * options of reduce() plus filter ('linear:DEG' | 'circular:right' | 'circular:left' | 'none' |
 * 'sweep:N'; default 'linear:0') and exposure (number > 0 or 'auto'; default 1). See Reduced.polariser.
 */
export function polariser(stokes, opts = {}) {
  const f = filterValue(opts.filter ?? 'linear:0'); // a bad filter fails before the image is reduced
  void f;
  const r = reduce(stokes, opts);
  try { return r.polariser(opts); } finally { r.free(); }
}
export { polariser as polarizer };

/** The wavelength spread (spec 1.1, 19.2-19.3) {width, height, dop, aolp}; inputs and options of reduce(). */
export function spread(stokes, opts = {}) {
  const r = reduce(stokes, opts);
  try { return r.spread(); } finally { r.free(); }
}

/**
 * A spread plot (spec 1.1, 19.4) as RGBA bytes: the inputs and options of reduce() plus plot
 * ('dop-spread' | 'aolp-spread'), overlay and exposure. See Reduced.spreadPlot.
 */
export function spreadPlot(stokes, opts = {}) {
  choice(opts.plot ?? 'dop-spread', 'spread plot', SPREAD_PLOTS); // fails before the image is reduced
  const r = reduce(stokes, opts);
  try { return r.spreadPlot(opts); } finally { r.free(); }
}

/**
 * The glyph overlay (spec 1.1, section 20) as RGBA bytes: the inputs and options of reduce() plus cell,
 * lineWidth and exposure. See Reduced.glyphs.
 */
export function glyphs(stokes, opts = {}) {
  const r = reduce(stokes, opts);
  try { return r.glyphs(opts); } finally { r.free(); }
}

/** The intensity image k * S0 per channel (spec 1.1, 16.3) as RGBA bytes: polariser() with filter 'none'. */
export function intensity(stokes, opts = {}) {
  return polariser(stokes, { ...opts, filter: 'none' });
}

/**
 * Per-pixel derived quantities (library polvis_derive_maps) from the reduced vectors: Float32Arrays
 * dop, dolp, docp (not clamped), aolp (degrees in (-90, 90], counter-clockwise from image right, y up),
 * ellipticity (chi in degrees, [-45, 45], > 0 right-handed), and the Uint8Array cause (indices into
 * SANITY_CAUSES). NaN marks an undefined value (invalid pixel; aolp where L = 0; ellipticity where
 * P = 0). Takes the inputs and options of reduce().
 */
export function derived(stokes, opts = {}) {
  const r = reduce(stokes, opts);
  try { return r.derived(); } finally { r.free(); }
}

/**
 * Shades reduced records directly (spec R10-R13): `reduced` holds width * height records of S0, S1,
 * S2, S3, Y; `causes` (needed for mode 'sanity'; computed from the records when omitted, as one-channel
 * pixels) one sanity cause per pixel. Returns RGBA bytes.
 */
export function shade(reduced, causes, { width, height, mode = 'dop', overlay = 'none', exposure = 1, raw = false } = {}) {
  if (!(reduced instanceof Float64Array)) reduced = Float64Array.from(reduced);
  if (width === undefined && height === undefined) { width = reduced.length / REDUCED_STRIDE; height = 1; }
  [width, height] = dims({ width, height });
  const n = width * height;
  if (reduced.length !== n * REDUCED_STRIDE) throw badArg(`reduced must hold ${n} x 5 values`);
  const m = modeValue(mode), o = overlayValue(overlay), flags = rawValue(raw, mode);
  const s = new Scope();
  try {
    const rp = s.bytes(reduced);
    const cp = s.alloc(n);
    if (causes) {
      if (causes.length !== n) throw badArg(`causes must hold ${n} values`);
      u8().set(causes, cp);
    } else {
      const st = s.alloc(32);
      for (let i = 0; i < n; i++) {
        const v = dv();
        for (let c = 0; c < 4; c++) v.setFloat64(st + 8 * c, reduced[i * 5 + c], true);
        u8()[cp + i] = wasm.polvis_sanity_cause(st);
      }
    }
    let k = exposureValue(exposure);
    if (k === 'auto') {
      const kp = s.alloc(8);
      check(wasm.pw_auto_exposure(rp, n, kp));
      k = dv().getFloat64(kp, true);
    }
    const out = s.alloc(4 * n);
    check(wasm.pw_shade_rgba(m, o, k, flags, rp, cp, width, height, out, 0));
    return u8().slice(out, out + 4 * n);
  } finally { s.free(); }
}

// ---- Colour keys ------------------------------------------------------------------------------------------
/** Sanity key swatches, top to bottom: [cause, label], as in polvis-c. */
export const KEY_SANITY_ITEMS = Object.freeze([['dop', 'DOP>1'], ['s0-zero', 'S0=0'], ['s0-negative', 'S0<0'],
                                               ['nonfinite', 'NaN/Inf'], ['clean', 'ok']]);

function ramp(h, top, bottom) {
  const v = new Float64Array(h);
  for (let j = 0; j < h; j++) v[j] = top + (bottom - top) * (h > 1 ? j / (h - 1) : 0);
  v[h - 1] = bottom;
  return v;
}

/**
 * The colour key (legend) of a mode and composition, as {width, height, data} with RGBA bytes: the
 * key area polvis-c draws (--legend) and the Python binding's polvis.key returns, without text. Shapes
 * (size >= 2): dop and chirality a ramp `size` high and max(12, size / 4) wide (DOP 1..0 of horizontal
 * light; S3/S0 = +1..-1); top a size x size square (|chi| 0..45 degrees left to right, DOP 1..0 top to
 * bottom); plane a disc of radius (size - 1) / 2 (angle counter-clockwise, y up; radius = DoLP; black
 * outside); sanity five swatches of side max(1, size / 5) (KEY_SANITY_ITEMS); s1, s2, s3 (spec 17.3)
 * a ramp like chirality's of Sj/S0 = +1 (top, the colour of v > 0) .. -1 (bottom). Overlays are drawn over the
 * linear grey `grey` (default KEY_GREY) at exposure 1.
 */
export function key(mode = 'dop', overlay = 'none', { size = 256, grey = KEY_GREY } = {}) {
  modeValue(mode);
  overlayValue(overlay);
  if (!Number.isInteger(size) || size < 2 || size > 32768) throw badParam(`key size must be an integer in 2..32768; got ${size}`);
  if (typeof grey !== 'number' || !Number.isFinite(grey)) throw badParam(`key grey must be a finite number; got ${grey}`);
  const g = Math.min(Math.max(grey, 0), 1);
  let w, h, rec, causes = null, mask = null;
  const set = (i, s0, s1, s2, s3) => { rec[i * 5] = s0; rec[i * 5 + 1] = s1; rec[i * 5 + 2] = s2; rec[i * 5 + 3] = s3; rec[i * 5 + 4] = g; };
  if (mode === 'dop' || mode === 'chirality') {
    w = Math.max(12, Math.floor(size / 4)); h = size;
    const v = ramp(size, 1, mode === 'dop' ? 0 : -1);
    rec = new Float64Array(w * h * 5);
    for (let j = 0; j < h; j++)
      for (let i = 0; i < w; i++) mode === 'dop' ? set(j * w + i, 1, v[j], 0, 0) : set(j * w + i, 1, 0, 0, v[j]);
  } else if (COMPONENT_MODES.includes(mode)) {
    // spec 17.3: v = Sj/S0 from +1 (top, Cplus) through 0 to -1 (bottom, Cminus), normalised form
    w = Math.max(12, Math.floor(size / 4)); h = size;
    const v = ramp(size, 1, -1), c = 1 + COMPONENT_MODES.indexOf(mode);
    rec = new Float64Array(w * h * 5);
    for (let j = 0; j < h; j++)
      for (let i = 0; i < w; i++) { set(j * w + i, 1, 0, 0, 0); rec[(j * w + i) * 5 + c] = v[j]; }
  } else if (mode === 'top') {
    w = h = size;
    rec = new Float64Array(w * h * 5);
    const deg = Math.PI / 180;
    for (let j = 0; j < h; j++) {
      const d = j === size - 1 ? 0 : 1 - j / (size - 1);
      for (let i = 0; i < w; i++) {
        const chi = 45 * i / (size - 1);
        set(j * w + i, 1, d * Math.cos(2 * chi * deg), 0, d * Math.sin(2 * chi * deg));
      }
    }
  } else if (mode === 'plane') {
    const R = Math.floor((size - 1) / 2);
    w = h = 2 * R + 1;
    rec = new Float64Array(w * h * 5);
    mask = new Uint8Array(w * h);
    for (let j = 0; j < h; j++)
      for (let i = 0; i < w; i++) {
        const dx = i - R, dy = R - j, rho2 = dx * dx + dy * dy;
        const r = Math.sqrt(rho2) / (R + 0.5);
        const safe = rho2 > 0 ? rho2 : 1;
        set(j * w + i, 1, r > 0 ? r * (dx * dx - dy * dy) / safe : 0, r > 0 ? r * (2 * dx * dy) / safe : 0, 0);
        mask[j * w + i] = r > 1 ? 1 : 0;
      }
  } else {
    const sw = Math.max(1, Math.floor(size / 5));
    w = sw; h = 5 * sw;
    rec = new Float64Array(w * h * 5);
    causes = new Uint8Array(w * h);
    for (let j = 0; j < h; j++)
      for (let i = 0; i < w; i++) {
        set(j * w + i, 1, 0, 0, 0);
        causes[j * w + i] = SANITY_CAUSES.indexOf(KEY_SANITY_ITEMS[Math.floor(j / sw)][0]);
      }
  }
  const data = shade(rec, causes ?? new Uint8Array(w * h), { width: w, height: h, mode, overlay, exposure: 1 });
  if (mask) for (let i = 0; i < mask.length; i++) if (mask[i]) data.fill(0, 4 * i, 4 * i + 3);
  return { width: w, height: h, data };
}

// ---- OpenEXR ---------------------------------------------------------------------------------------------
// Every half value as a float (exact: binary16 is a subset of binary32), made once, on first use.
let HALF_TABLE = null;
function halfToFloat(bits, out) {
  if (!HALF_TABLE) {
    HALF_TABLE = new Float32Array(65536);
    for (let h = 0; h < 65536; h++) {
      const s = h & 0x8000 ? -1 : 1, e = (h >> 10) & 31, m = h & 1023;
      HALF_TABLE[h] = e === 0 ? s * m * 5.960464477539063e-8 /* 2^-24 */
        : e === 31 ? (m ? NaN : s * Infinity) : s * (1024 + m) * 2 ** (e - 25);
    }
  }
  for (let i = 0; i < bits.length; i++) out[i] = HALF_TABLE[bits[i]];
  return out;
}

function selectPart(info, part) {
  const n = info.parts.length;
  if (part === undefined || part === null) return info.firstStokesPart < 0 ? 0 : info.firstStokesPart;
  if (typeof part === 'number' || /^[0-9]+$/.test(String(part))) {
    const i = Number(part);
    if (i >= n) throw new ExrError(2, `no part ${part} (the file has ${n} part${n === 1 ? '' : 's'})`);
    return i;
  }
  const i = info.parts.findIndex((p) => p.name === String(part));
  if (i < 0) throw new ExrError(2, `no part named '${part}'`);
  return i;
}

/**
 * Reads an OpenEXR file held in memory (Uint8Array / ArrayBuffer) with polvis-c's reader (OpenEXRCore).
 * Options: part (index or name; default the first part holding a Stokes channel, as polvis-c), and the
 * layout options of reduce() (layer, channel, band, handedness) for the detected layout.
 * Returns {width, height, part, channels: [{name, type ('half'|'float'|'uint'), data}], handedness,
 * chromaticities, layout (what reduce() would find, or null), layoutError (the PolvisError, or null),
 * info: {reader, parts: [{index, name, storage, dataWindow, displayWindow, compression, lineOrder,
 * tiles, channels, handedness, chromaticities}]}} - the facts of polvis-c --info. Half samples are
 * converted to float exactly, uint stays Uint32Array. Pass the result to visualise/reduce/derived.
 * Throws ExrError when the file cannot be read.
 */
export function openExr(bytes, opts = {}) {
  if (bytes instanceof ArrayBuffer) bytes = new Uint8Array(bytes);
  if (!ArrayBuffer.isView(bytes)) throw new TypeError('polvis: openExr takes a Uint8Array or an ArrayBuffer');
  const s = new Scope();
  let f = 0;
  try {
    const data = s.bytes(bytes);
    const out = s.alloc(4), err = s.alloc(512);
    u8()[err] = 0;
    let st = wasm.pw_exr_open(data, bytes.byteLength, out, err, 512);
    if (st) throw new ExrError(st, cstr(err));
    f = dv().getUint32(out, true);
    const info = takeJson(wasm.pw_exr_info_json(f));
    const part = selectPart(info, opts.part);
    const p = info.parts[part];
    if (p.handednessBadType && !opts.handedness)
      throw new ExrError(2, 'the polarisationHandedness attribute is not a string (override it with handedness)');
    const width = p.dataWindow[2] - p.dataWindow[0] + 1, height = p.dataWindow[3] - p.dataWindow[1] + 1;
    const n = p.channels.length;
    if (n === 0) {
      return { width, height, part, channels: [], handedness: p.handedness, chromaticities: p.chromaticities,
               layout: null, layoutError: new PolvisError(10, 'the part has no channels at all'), info };
    }
    const needed = s.alloc(n), outs = s.alloc(4 * n);
    const sizes = p.channels.map((c) => (c.type === 'half' ? 2 : 4));
    const maxPixels = opts.maxPixels ?? DEFAULT_MAX_PIXELS;
    // pw_exr_decode checks the part (storage, sampling of the decoded channels, size) before decoding
    const bufs = p.channels.map((c, i) => {
      const ok = c.sampling[0] === 1 && c.sampling[1] === 1;
      u8()[needed + i] = ok ? 1 : 0;
      return ok ? s.alloc(width * height * sizes[i]) : 0;
    });
    bufs.forEach((b, i) => dv().setUint32(outs + 4 * i, b, true));
    st = wasm.pw_exr_decode(f, part, needed, outs, maxPixels, err, 512);
    if (st) throw new ExrError(st, cstr(err));
    const channels = p.channels.map((c, i) => {
      let arr = null, bits = null;
      if (bufs[i]) {
        const raw = memory.buffer.slice(bufs[i], bufs[i] + width * height * sizes[i]);
        if (c.type === 'half') bits = new Uint16Array(raw);
        arr = bits ? halfToFloat(bits, new Float32Array(width * height))
          : c.type === 'float' ? new Float32Array(raw) : new Uint32Array(raw);
      }
      const ch = { name: c.name, type: c.type, sampling: c.sampling, data: arr };
      if (bits) Object.defineProperty(ch, 'halfBits', { value: bits }); // not enumerable
      return ch;
    });
    const result = { width, height, part, channels, handedness: p.handedness, chromaticities: p.chromaticities,
                     handednessBadType: p.handednessBadType, layout: null, layoutError: null, info };
    const ls = new Scope();
    try {
      const L = createLayout(ls, channels.map((c) => c.name), opts, opts.handedness ?? p.handedness,
                             p.chromaticities);
      wasm.polvis_layout_destroy(L.ptr);
      result.layout = L.info;
    } catch (e) {
      if (!(e instanceof PolvisError)) throw e;
      result.layoutError = e;
    } finally { ls.free(); }
    return result;
  } finally {
    if (f) wasm.pw_exr_close(f);
    s.free();
  }
}

// ---- Camera input (spec 1.1, Appendix E) -----------------------------------------------------------------
/** The mosaics of spec E.1, in the order of their C values 1..2. */
export const MOSAICS = Object.freeze(['sony-mono', 'sony-rgb']);
const CAMERA_COLOURS = ['R', 'G', 'B'];

function checkExposures(exposures, bits, black) {
  if (!Array.isArray(exposures) || exposures.length === 0) throw badArg('exposures must be a non-empty array');
  const { width, height, depth } = exposures[0];
  for (const e of exposures) {
    if (!e || !(e.codes instanceof Uint8Array || e.codes instanceof Uint16Array))
      throw badArg('an exposure is {width, height, depth, codes: Uint8Array | Uint16Array}');
    if (e.width !== width || e.height !== height || e.depth !== depth)
      throw badParam('the exposures must match in size and bit depth (spec E.6)');
    if (!(Number.isInteger(e.width) && e.width > 0 && Number.isInteger(e.height) && e.height > 0) ||
        e.codes.length !== e.width * e.height)
      throw badArg(`an exposure of ${e.width} x ${e.height} needs ${e.width * e.height} codes`);
  }
  if (depth !== 8 && depth !== 16) throw badParam(`bit depth ${depth}: camera input is 8 or 16 bits (spec E.3)`);
  const n = bits ?? depth;
  if (!(Number.isInteger(n) && n >= 1 && n <= depth)) throw badParam(`bits ${bits}: 1..${depth} (the PNG's depth)`);
  const full = 2 ** n - 1;
  if (!(Number.isInteger(black) && black >= 0 && black < full)) throw badParam(`black ${black}: 0 <= b < 2^${n} - 1`);
  for (const e of exposures)
    for (let i = 0; i < e.codes.length; i++)
      if (e.codes[i] > full) throw badParam(`a code ${e.codes[i]} exceeds 2^${n} - 1 = ${full} (bits, spec E.3)`);
  return { width, height, bits: n, full };
}

/**
 * The recovered Stokes image of spec E.7 from camera data: a raw mosaic ({mosaic: 'sony-mono' |
 * 'sony-rgb', exposures: [one image]}, E.1-E.5) or a polariser stack ({angles: [deg...], qwp: [deg...],
 * exposures: [one per angle, then one per qwp angle]}, E.6, E.6a). An exposure is {width, height, depth
 * (8 | 16), codes (Uint8Array | Uint16Array, row 0 at the top)}; bits (default: the depth) and black
 * (default 0) as E.3. Returns {width, height, names (S0 S1 S2 [S3], or S0.R ... S2.B), values
 * (Float32Array, names.length per pixel), saturated (pixels)}: reduce(values, {width, height, layout:
 * names}) renders every plot. Throws PolvisError for bad data (a code above 2^bits - 1, sizes that differ).
 */
export function cameraStokes({ mosaic, angles, qwp = [], exposures, bits, black = 0 } = {}) {
  if ((mosaic === undefined) === (angles === undefined)) throw badArg('give either mosaic or angles');
  const ex = checkExposures(exposures, bits, black);
  const { width, height } = ex, px = width * height;
  const s = new Scope();
  try {
    let names, values, saturated = 0;
    const put = (out, comps, colours, c) => { // out: pixels x 4 doubles -> values
      const f = new Float64Array(memory.buffer, out, 4 * px);
      const step = names.length;
      for (let p = 0; p < px; p++)
        for (let k = 0; k < comps; k++) values[p * step + k * colours + c] = f[4 * p + k];
    };
    if (mosaic !== undefined) {
      choice(mosaic, 'mosaic', MOSAICS);
      if (exposures.length !== 1) throw badArg('a mosaic is one exposure');
      const id = MOSAICS.indexOf(mosaic) + 1;
      const params = s.alloc(16);
      check(wasm.polvis_camera_params_init_size(params, 16));
      const v = dv();
      v.setUint32(params + 4, id, true);
      v.setUint32(params + 8, ex.bits, true);
      v.setUint32(params + 12, black, true);
      const raw = s.alloc(2 * px);
      new Uint16Array(memory.buffer, raw, px).set(exposures[0].codes);
      const np = wasm.polvis_mosaic_plane_count(id), colours = np / 4;
      const planes = s.alloc(8 * np * px), sat = s.alloc(px), ang = s.alloc(32), out = s.alloc(32 * px);
      check(wasm.polvis_demosaic(params, raw, width, width, height, planes, sat), '', mosaic);
      new Float64Array(memory.buffer, ang, 4).set([0, 45, 90, 135]);
      names = [];
      for (let k = 0; k < 3; k++)
        for (let c = 0; c < colours; c++) names.push(colours === 1 ? `S${k}` : `S${k}.${CAMERA_COLOURS[c]}`);
      values = new Float32Array(px * names.length);
      for (let c = 0; c < colours; c++) {
        check(wasm.polvis_stokes_from_angles(ang, 4, planes + 32 * c, np, sat, px, out, 4), '', mosaic);
        put(out, 3, colours, c);
      }
      saturated = new Uint8Array(memory.buffer, sat, px).reduce((a, b) => a + (b ? 1 : 0), 0);
    } else {
      const all = [...angles, ...qwp].map(Number);
      if (angles.length < 3) throw badParam('three or more angles (spec E.6)');
      if (exposures.length !== all.length)
        throw badArg(`${all.length} angles but ${exposures.length} exposures`);
      const n = all.length, ang = s.alloc(8 * n), q = s.alloc(n), inp = s.alloc(8 * n * px);
      const sat = s.alloc(px), out = s.alloc(32 * px);
      new Float64Array(memory.buffer, ang, n).set(all);
      new Uint8Array(memory.buffer, q, n).set(all.map((_, i) => (i >= angles.length ? 1 : 0)));
      const I = new Float64Array(memory.buffer, inp, n * px), S = new Uint8Array(memory.buffer, sat, px);
      S.fill(0);
      for (let i = 0; i < n; i++) {
        const codes = exposures[i].codes;
        for (let p = 0; p < px; p++) {
          I[p * n + i] = (codes[p] - black) / ex.full; // (E-3)
          if (codes[p] === ex.full) S[p] = 1; // (E.5)
        }
      }
      saturated = S.reduce((a, b) => a + b, 0);
      check(wasm.polvis_stokes_from_exposures(ang, q, n, inp, n, sat, px, out, 4), '', 'angles');
      names = qwp.length ? ['S0', 'S1', 'S2', 'S3'] : ['S0', 'S1', 'S2'];
      values = new Float32Array(px * names.length);
      put(out, names.length, 1, 0);
    }
    return { width, height, names, values, saturated };
  } finally {
    s.free();
  }
}

// ---- Per-channel sheet (spec 1.1, 19.1) --------------------------------------------------------------
/** The per-channel sheet: black pixels between tiles, rows of the label strip above each tile (19.1). */
export const SHEET_GUTTER = 4;
export const SHEET_LABEL = 14;

/**
 * The geometry of a sheet of n tiles of width x height (spec 19.1): {width, height, tiles: [{x, y}]},
 * the (x, y) of each tile's label strip; its plot lies SHEET_LABEL rows lower.
 */
export function sheetLayout(n, width, height) {
  let cols = 1;
  while (cols * cols < n) cols++;
  const rows = Math.ceil(n / cols), tw = width + SHEET_GUTTER, th = height + SHEET_LABEL + SHEET_GUTTER;
  return { width: cols * tw - SHEET_GUTTER, height: rows * th - SHEET_GUTTER,
           tiles: Array.from({ length: n }, (_, i) => ({ x: (i % cols) * tw, y: Math.floor(i / cols) * th })) };
}

/**
 * The per-channel sheet of spec 1.1, 19.1 (polvis-c --per-channel): the plot of `mode` (1-5, s1..s3 with
 * `raw`, or 'glyphs' with `cell` and `lineWidth`) once per channel of the layout, in spec order, each the
 * CHANNEL reduction of that channel with one exposure k for all ('auto': the image's k, which does not
 * depend on the reduction), in ceil(sqrt(N)) columns under black label strips of SHEET_LABEL rows, with
 * SHEET_GUTTER black pixels between tiles. The strips stay black: their content (polvis-c writes the
 * channel's suffix) is presentation, which no conformance output compares. Other options as reduce()'s,
 * without channel, band or reduction. Returns {width, height, rgba, channels (the suffixes)}.
 */
export function perChannel(stokes, opts = {}) {
  const { mode = 'dop', overlay = 'none', raw = false, cell = GLYPH_CELL, lineWidth = GLYPH_LINE_WIDTH } = opts;
  if (opts.channel != null || opts.band != null || (opts.reduction != null && opts.reduction !== 'mean'))
    throw badParam('the per-channel sheet renders every channel: it takes no channel, band or reduction');
  if (mode !== 'glyphs') choice(mode, 'mode', MODES);
  const base = reduce(stokes, opts);
  let k, channels, w, h;
  try {
    k = opts.exposure === 'auto' ? base.autoExposure() : (opts.exposure ?? 1);
    channels = base.layout.channels.map((c) => c.suffix ?? 'S0');
    w = base.width; h = base.height;
  } finally { base.free(); }
  const tiles = channels.map((suffix) => {
    const r = reduce(stokes, { ...opts, channel: suffix });
    try {
      return mode === 'glyphs' ? r.glyphs({ cell, lineWidth, exposure: k }) : r.render({ mode, overlay, exposure: k, raw });
    } finally { r.free(); }
  });
  const g = sheetLayout(tiles.length, w, h);
  const rgba = new Uint8Array(g.width * g.height * 4);
  for (let i = 3; i < rgba.length; i += 4) rgba[i] = 255;
  tiles.forEach((t, i) => {
    const { x, y } = g.tiles[i];
    for (let row = 0; row < h; row++)
      rgba.set(t.subarray(row * w * 4, (row + 1) * w * 4), ((y + SHEET_LABEL + row) * g.width + x) * 4);
  });
  return { width: g.width, height: g.height, rgba, channels };
}
