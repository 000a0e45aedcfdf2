// perChannel() and sheetLayout() (spec 19.1): the geometry from the spec's rule, the tiles from the
// CHANNEL reductions rendered on their own, the gutters and strips black.
import test from 'node:test';
import assert from 'node:assert/strict';
import * as polvis from '../src/index.js';

test('sheet: the layout of 19.1 (ceil(sqrt(N)) columns, 14-row strips, 4-pixel gutters)', () => {
  assert.deepEqual(polvis.sheetLayout(5, 12, 6), { width: 44, height: 44,
    tiles: [{ x: 0, y: 0 }, { x: 16, y: 0 }, { x: 32, y: 0 }, { x: 0, y: 24 }, { x: 16, y: 24 }] });
  assert.deepEqual(polvis.sheetLayout(1, 3, 2), { width: 3, height: 16, tiles: [{ x: 0, y: 0 }] });
  assert.equal(polvis.sheetLayout(10, 1, 1).width, 4 * 5 - 4);
});

test('sheet: each tile is the CHANNEL reduction of its channel, one k; the rest is black', () => {
  const w = 3, h = 2, px = w * h, v = new Float32Array(px * 12);
  for (let p = 0; p < px; p++)
    for (let c = 0; c < 3; c++) v.set([0.5 + 0.1 * c, 0.3 * (c - 1), 0.1 * p / px, 0.05 * c], 12 * p + 4 * c);
  const sh = polvis.perChannel(v, { width: w, height: h, layout: 'rgb', mode: 'plane', overlay: 'direct', exposure: 1.5 });
  assert.deepEqual(sh.channels, ['R', 'G', 'B']);
  assert.deepEqual([sh.width, sh.height], [2 * (w + 4) - 4, 2 * (h + 18) - 4]);
  const g = polvis.sheetLayout(3, w, h);
  for (const [i, ch] of ['R', 'G', 'B'].entries()) {
    const want = polvis.visualise(v, { width: w, height: h, layout: 'rgb', mode: 'plane', overlay: 'direct',
                                       exposure: 1.5, channel: ch });
    for (let y = 0; y < h; y++)
      for (let x = 0; x < w; x++)
        for (let q = 0; q < 4; q++)
          assert.equal(sh.rgba[((g.tiles[i].y + 14 + y) * sh.width + g.tiles[i].x + x) * 4 + q],
                       want[(y * w + x) * 4 + q], `tile ${ch} (${x}, ${y})`);
  }
  let lit = 0;
  for (let i = 0; i < sh.rgba.length; i += 4) lit += sh.rgba[i] || sh.rgba[i + 1] || sh.rgba[i + 2] ? 1 : 0;
  assert.ok(lit <= 3 * px, 'only the tiles are drawn');
  assert.throws(() => polvis.perChannel(v, { width: w, height: h, layout: 'rgb', channel: 'G' }), polvis.PolvisError);
});
