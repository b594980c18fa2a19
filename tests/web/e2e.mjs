// End to end in a real headless browser (Playwright driving Debian's chromium):
// load a scan, draw a region of interest, recognize, accept one detection and
// reject another, nudge and refine the accepted one by ICP, undo, export the
// world model; the glTF must pass the Khronos validator and hold exactly the
// accepted objects at their poses (1e-6). Then the page is opened in a new
// tab and must draw the stored scan and its detections again. (How fast it
// does is measured by benchmarks/serve/page_load.mjs.)
import fs from 'node:fs';
import path from 'node:path';
import { chromium } from 'playwright-core';
import validator from 'gltf-validator';
import { makeWorkspace, startServer, api, check, env } from './fixture.mjs';

const dir = path.join(env('ARTISAN_TEST_TMP'), 'serve_e2e');
const fx = makeWorkspace(dir, { seed: 3 });
const server = await startServer(fx);
const browser = await chromium.launch({
  executablePath: process.env.CHROMIUM || '/usr/bin/chromium',
  args: ['--no-sandbox', '--enable-unsafe-swiftshader', '--use-angle=swiftshader'],
});
let failed = false;
try {
  const page = await browser.newPage({ viewport: { width: 1400, height: 900 } });
  const pageErrors = [];
  page.on('pageerror', (e) => pageErrors.push(String(e)));
  await page.goto(server.url + '/');
  await page.waitForSelector('body[data-ready="1"]');

  // Load the scan from the workspace's files.
  await page.selectOption('#file-select', fx.scan);
  await page.click('#load-scan');
  await page.waitForFunction(() => document.querySelectorAll('#scan-select option').length === 1 &&
                                   document.body.dataset.scan);
  const size = await page.$eval('#range-canvas', (c) => [c.width, c.height]);
  check(size[0] === 256 && size[1] === 256, `the range image is drawn at 256 x 256 (${size})`);

  // Draw a region of interest by mouse on the range image.
  const box = await page.locator('#range-canvas').boundingBox();
  const at = (u, v) => [box.x + (u + 0.5) * box.width / 256, box.y + (v + 0.5) * box.height / 256];
  await page.mouse.move(...at(12, 20));
  await page.mouse.down();
  await page.mouse.move(...at(100, 120), { steps: 5 });
  await page.mouse.move(...at(243, 235), { steps: 5 });
  await page.mouse.up();
  const roiText = await page.textContent('#roi-text');
  check(roiText === 'region: 12,20 to 244,236', `the region follows the mouse (${roiText})`);

  // With nothing accepted yet the world model is empty, and still valid glTF.
  const empty = await api(server.url, 'POST', 'export', { out: 'empty.gltf' });
  check(empty.objects.length === 0, 'an export before any decision holds no object');
  const emptyReport = await validator.validateBytes(new Uint8Array(fs.readFileSync(path.join(dir, 'exports', 'empty.gltf'))));
  check(emptyReport.issues.numErrors === 0, `the empty world model validates (${emptyReport.issues.numErrors} errors)`);

  // Recognize every model (through the library index), with progress.
  await page.click('#recognize');
  await page.waitForSelector('#job-status[data-state="done"]', { timeout: 180000 });
  await page.waitForFunction(() => document.querySelectorAll('#detections tbody tr').length > 0);
  const rows = await page.$$eval('#detections tbody tr', (trs) => trs.map((tr) => Number(tr.dataset.id)));
  check(rows.length >= 2, `recognition found ${rows.length} objects (2 or more needed)`);
  const runs = await api(server.url, 'GET', 'runs');
  const run = runs[runs.length - 1];
  check(run.roi_id !== null, 'the run was recorded with the drawn region');
  const rois = await api(server.url, 'GET', `scans/${run.scan_id}/rois`);
  const roi = rois.find((r) => r.id === run.roi_id);
  check(roi.x0 === 12 && roi.y0 === 20 && roi.x1 === 244 && roi.y1 === 236, 'the stored region is the drawn one');

  // Accept the first, reject the second.
  const [keep, drop] = rows;
  await page.click(`#detections tr[data-id="${keep}"] button[data-decide="accepted"]`);
  await page.waitForSelector(`#detections tr[data-id="${keep}"] td.accepted`);
  await page.click(`#detections tr[data-id="${drop}"] button[data-decide="rejected"]`);
  await page.waitForSelector(`#detections tr[data-id="${drop}"] td.rejected`);
  const drawn = await page.evaluate(() => window.artisan.drawn);
  check(drawn.some((d) => d.id === keep && d.decision === 'accepted'), 'the accepted detection is drawn in 3-D');

  // Nudge the accepted one, refine it by ICP, nudge again and undo that nudge.
  await page.click(`#detections tr[data-id="${keep}"] td:first-child`);
  const before = await api(server.url, 'GET', `detections/${keep}`);
  await page.click('button[data-nudge="x+"]');
  await page.waitForFunction(async ([id, v]) => {
    const r = await fetch(`/api/detections/${id}`); return (await r.json()).version > v;
  }, [keep, before.version]);
  let det = await api(server.url, 'GET', `detections/${keep}`);
  check(Math.abs(det.pose[0][3] - before.pose[0][3] - 0.005) < 1e-9, 'a nudge moves the pose 5 mm along x');
  await page.click('#refine');
  await page.waitForFunction(() => /ICP matched/.test(document.getElementById('edit').textContent));
  det = await api(server.url, 'GET', `detections/${keep}`);
  check(det.adjusted_how === 'icp', 'ICP refined the nudged pose');
  const shift = Math.hypot(det.pose[0][3] - before.pose[0][3], det.pose[1][3] - before.pose[1][3],
                           det.pose[2][3] - before.pose[2][3]);
  check(shift < 0.004, `ICP pulls the nudged model back near its recognized place (${(shift * 1000).toFixed(2)} mm from it)`);
  const refined = det.pose;
  await page.click('button[data-nudge="rz+"]');
  await page.waitForFunction(async (id) => {
    const r = await fetch(`/api/detections/${id}`); return (await r.json()).adjusted_how === 'nudge';
  }, keep);
  await page.click('#undo');
  await page.waitForFunction(() => /undone: adjust/.test(document.getElementById('undo-text').textContent));
  det = await api(server.url, 'GET', `detections/${keep}`);
  check(JSON.stringify(det.pose) === JSON.stringify(refined), 'undo restores the refined pose exactly');

  // A change made against an old version is refused, and changes nothing.
  const stale = await fetch(`${server.url}/api/detections/${keep}/decision`, {
    method: 'POST', headers: { 'Content-Type': 'application/json' },
    body: JSON.stringify({ decision: 'rejected', if_version: 1 }) });
  check(stale.status === 409 && (await api(server.url, 'GET', `detections/${keep}`)).decision === 'accepted',
        'a decision against a stale version is a 409 and changes nothing');
  // Requests another site could send through the browser are refused.
  const forged = await fetch(`${server.url}/api/undo`, { method: 'POST', headers: { 'Content-Type': 'text/plain' } });
  const foreign = await fetch(`${server.url}/api/status`, { headers: { Origin: 'http://example.com' } });
  check(forged.status === 415 && foreign.status === 403, 'a POST that is not JSON (415) and a foreign origin (403) are refused');
  const post = (p, body) => fetch(`${server.url}/api/${p}`, {
    method: 'POST', headers: { 'Content-Type': 'application/json' }, body });
  const answers = await Promise.all([
    post('scans', JSON.stringify({ path: '../outside.arimg' })), post('scans', JSON.stringify({ path: 5 })),
    post('scans', '{"path": '), post('export', JSON.stringify({ out: '../site.gltf' })),
    post(`detections/${keep}/decision`, JSON.stringify({ decision: 'maybe' })),
    fetch(`${server.url}/api/nothing`), post('detections/99999/decision', JSON.stringify({ decision: 'accepted' }))]);
  const codes = answers.map((r) => r.status);
  const bodies = await Promise.all(answers.map((r) => r.json()));
  check(JSON.stringify(codes) === JSON.stringify([403, 400, 400, 403, 400, 404, 404]) && bodies.every((b) => b.error),
        `paths outside the workspace and malformed requests get a 4xx with a message (${codes})`);

  // Export the world model.
  await page.fill('#export-name', 'site.gltf');
  await page.click('#export');
  await page.waitForSelector('#export-result[data-objects]');
  const gltfPath = path.join(dir, 'exports', 'site.gltf');
  const bytes = new Uint8Array(fs.readFileSync(gltfPath));
  const report = await validator.validateBytes(bytes, {
    uri: 'site.gltf',
    externalResourceFunction: (uri) => Promise.resolve(new Uint8Array(fs.readFileSync(path.join(dir, 'exports', decodeURIComponent(uri))))),
  });
  const issues = report.issues;
  check(issues.numErrors === 0, `the glTF validates: ${issues.numErrors} errors, ${issues.numWarnings} warnings, ${issues.numInfos} infos` +
        (issues.numErrors ? '\n' + JSON.stringify(issues.messages.slice(0, 5), null, 1) : ''));
  const gltf = JSON.parse(fs.readFileSync(gltfPath, 'utf8'));
  const world = await api(server.url, 'GET', 'world');
  check(world.length === 1 && world[0].id === keep, 'the world model is exactly the accepted detection');
  check(gltf.nodes.length === 1 && gltf.scenes[0].nodes.length === 1, `the glTF holds ${gltf.nodes.length} node(s)`);
  const node = gltf.nodes[0];
  check(node.extras.detection_id === keep && node.extras.decision === 'accepted' &&
        node.extras.model === world[0].model && node.extras.source_scan === fx.scan,
        `node "${node.name}" names its model, decision and source scan`);
  // The accepted pose (model -> sensor) carried into the world by the scan's
  // pose as the simulator wrote it: computed here, not by the server.
  const sensorToWorld = JSON.parse(fs.readFileSync(fx.truth, 'utf8')).sensor_to_world;
  const pose = (await api(server.url, 'GET', `detections/${keep}`)).pose;
  let worst = 0;
  for (let r = 0; r < 4; ++r)
    for (let c = 0; c < 4; ++c) {
      let m = 0;
      for (let k = 0; k < 4; ++k) m += sensorToWorld[r][k] * pose[k][c];
      worst = Math.max(worst, Math.abs(node.matrix[c * 4 + r] - m));
    }
  check(worst < 1e-6, `the node's matrix is the accepted pose in the world frame (largest difference ${worst.toExponential(2)})`);
  check(gltf.meshes.length === 1 && node.mesh === 0, 'the model mesh is stored once');

  const tab = await browser.newPage({ viewport: { width: 1400, height: 900 } });
  await tab.goto(server.url + '/');
  await tab.waitForSelector('body[data-ready="1"]');
  const again = await tab.evaluate(() => ({ drawn: window.artisan.drawn, width: document.getElementById('range-canvas').width }));
  check(again.width === 256 && again.drawn.length === rows.length - 1 &&
        again.drawn.some((d) => d.id === keep && d.decision === 'accepted') && !again.drawn.some((d) => d.id === drop),
        'a new tab shows the stored scan with the accepted and the pending detection (the rejected one hidden)');
  await tab.close();
  await page.screenshot({ path: path.join(dir, 'page.png') });
  check(pageErrors.length === 0, `no script errors in the page (${pageErrors.join('; ')})`);
} catch (e) {
  failed = true;
  console.error(`FAILED: ${e.stack || e}`);
} finally {
  await browser.close();
  await server.stop();
}
process.exit(failed ? 1 : 0);
