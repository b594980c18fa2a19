// How fast the artisan serve page shows a stored 256 x 256 scan and its
// detections: a workspace with a scan of samples/scenes/pipe_rack.json (seed
// 3) and one recognition run, opened TABS times (default 20), each in a new
// tab of headless chromium (software WebGL). Two times per tab, to the scan's
// pictures and mesh and the detections' wireframes drawn: after the page
// loaded (its DOMContentLoaded: the page's own files read and three.js run)
// and after the navigation started.
//   node page_load.mjs [TABS] [--json FILE]    (scripts/run-serve-bench.sh)
import fs from 'node:fs';
import path from 'node:path';
import { execFileSync } from 'node:child_process';
import { chromium } from 'playwright-core';
import { makeWorkspace, startServer, env } from './fixture.mjs';

const args = process.argv.slice(2);
const jsonAt = args.indexOf('--json');
const jsonOut = jsonAt >= 0 ? args.splice(jsonAt, 2)[1] : null;
const tabs = Number(args[0] || 20);
const dir = path.join(env('ARTISAN_TEST_TMP'), 'serve_page_load');
const fx = makeWorkspace(dir, { seed: 3 });
execFileSync(fx.artisan, ['recognize', '--db', fx.db, '--scene', path.join(dir, fx.scan), '--all',
                          '--roi', '12,20,244,236', '--workspace', fx.workspace], { stdio: 'ignore' });
execFileSync(fx.artisan, ['world', 'decide', '--workspace', fx.workspace, '--detection', '1', 'accepted']);
const server = await startServer(fx);
const browser = await chromium.launch({
  executablePath: process.env.CHROMIUM || '/usr/bin/chromium',
  args: ['--no-sandbox', '--enable-unsafe-swiftshader', '--use-angle=swiftshader'],
});
const afterLoad = [], fromStart = [];
for (let k = 0; k < tabs; ++k) {
  const tab = await browser.newPage({ viewport: { width: 1400, height: 900 } });
  await tab.goto(server.url + '/');
  await tab.waitForSelector('body[data-ready="1"]');
  const t = await tab.evaluate(() => ({
    ready: window.artisan.timings.ready_ms, drawn: window.artisan.drawn.length,
    loaded: performance.getEntriesByType('navigation')[0].domContentLoadedEventStart,
    width: document.getElementById('range-canvas').width,
  }));
  if (t.drawn < 1 || t.width !== 256) throw new Error(`tab ${k}: ${t.drawn} detections on a ${t.width}-wide scan`);
  afterLoad.push(t.ready - t.loaded);
  fromStart.push(t.ready);
  await tab.close();
}
await browser.close();
await server.stop();
const stats = (v) => {
  const s = [...v].sort((a, b) => a - b);
  return { median: s[Math.floor(s.length / 2)], p90: s[Math.floor(0.9 * (s.length - 1))], max: s[s.length - 1] };
};
const result = { tabs, after_page_load_ms: stats(afterLoad), after_navigation_start_ms: stats(fromStart) };
console.log(JSON.stringify(result));
if (jsonOut) fs.writeFileSync(jsonOut, JSON.stringify(result, null, 2) + '\n');
