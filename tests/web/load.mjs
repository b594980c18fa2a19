// Concurrent API clients on the loopback: CLIENTS clients (default 50), each
// on its own keep-alive connection, for SECONDS seconds (default 60), mixing
// reads (a detection, its run, the world model, the history) with decisions
// on a few shared detections (so that writers collide on the same rows).
// Every request must succeed, and no decision may be lost: each
// detection's version must have risen by exactly the decisions acknowledged
// on it, and the workspace's history must hold exactly those decisions.
//   node load.mjs [SECONDS] [CLIENTS] [--json FILE]
import http from 'node:http';
import fs from 'node:fs';
import path from 'node:path';
import { execFileSync } from 'node:child_process';
import { makeWorkspace, startServer, api, check, env } from './fixture.mjs';

const args = process.argv.slice(2);
const jsonAt = args.indexOf('--json');
const jsonOut = jsonAt >= 0 ? args.splice(jsonAt, 2)[1] : null;
const seconds = Number(args[0] || 60), clients = Number(args[1] || 50);
const dir = path.join(env('ARTISAN_TEST_TMP'), 'serve_load');
const fx = makeWorkspace(dir, { seed: 5 });
// Two recognition runs give the detections the clients decide on.
for (let k = 0; k < 2; ++k)
  execFileSync(fx.artisan, ['recognize', '--db', fx.db, '--scene', path.join(dir, fx.scan), '--all',
                            '--seed', String(k + 1), '--workspace', fx.workspace], { stdio: 'ignore' });
const server = await startServer(fx, ['--threads', String(clients + 8)]);
const detections = await api(server.url, 'GET', 'detections');
check(detections.length >= 2, `${detections.length} detections to decide on`);
const initialVersion = new Map(detections.map((d) => [d.id, d.version]));

function request(agent, method, p, body) {
  return new Promise((resolve) => {
    const data = body ? JSON.stringify(body) : null;
    const t0 = process.hrtime.bigint();
    const req = http.request(`${server.url}/api/${p}`, {
      method, agent, headers: method === 'POST' ? { 'Content-Type': 'application/json', 'Content-Length': Buffer.byteLength(data || '') } : {},
    }, (res) => {
      let text = '';
      res.on('data', (c) => { text += c; });
      res.on('end', () => resolve({ status: res.statusCode, text, ms: Number(process.hrtime.bigint() - t0) / 1e6 }));
    });
    req.on('error', (e) => resolve({ status: 0, text: String(e), ms: Number(process.hrtime.bigint() - t0) / 1e6 }));
    if (data) req.write(data);
    req.end();
  });
}

const acked = new Map();  // detection id -> decisions acknowledged
let requests = 0;
const failures = [];
const latencies = [];
const deadline = Date.now() + seconds * 1000;
async function client(k) {
  const agent = new http.Agent({ keepAlive: true, maxSockets: 1 });
  const det = detections[k % detections.length];
  let n = 0;
  while (Date.now() < deadline) {
    const step = n++ % 5;
    const r = step === 0 ? await request(agent, 'POST', `detections/${det.id}/decision`,
                                         { decision: (n + k) % 2 ? 'accepted' : 'rejected' })
      : step === 1 ? await request(agent, 'GET', `detections/${det.id}`)
      : step === 2 ? await request(agent, 'GET', `runs/${det.run_id}`)
      : step === 3 ? await request(agent, 'GET', 'world')
      : await request(agent, 'GET', 'history');
    ++requests;
    latencies.push(r.ms);
    if (r.status !== 200) failures.push(`${r.status} ${r.text.slice(0, 200)}`);
    else if (step === 0) acked.set(det.id, (acked.get(det.id) || 0) + 1);
  }
  agent.destroy();
}
const t0 = Date.now();
await Promise.all(Array.from({ length: clients }, (_, k) => client(k)));
const elapsed = (Date.now() - t0) / 1000;
let failed = false;
try {
  check(failures.length === 0, `${requests} requests from ${clients} clients in ${elapsed.toFixed(1)} s, ${failures.length} failed` +
        (failures.length ? ': ' + failures.slice(0, 3).join(' | ') : ''));
  const after = await api(server.url, 'GET', 'detections');
  let lost = 0, decisions = 0;
  for (const d of after) {
    const n = acked.get(d.id) || 0;
    decisions += n;
    if (d.version - initialVersion.get(d.id) !== n) ++lost;
  }
  check(lost === 0, `every acknowledged decision is stored: ${decisions} decisions, versions agree on all ${after.length} detections`);
  await server.stop();
  // The history, read from the file after the server stopped.
  const history = JSON.parse(execFileSync(fx.artisan, ['world', 'history', '--workspace', fx.workspace,
                                                       '--limit', '0', '--json'],
                                            { maxBuffer: 1 << 30 }));
  const stored = history.filter((h) => h.action === 'decide').length;
  check(stored === decisions, `the workspace file's history holds the ${decisions} decisions (${stored})`);
  latencies.sort((a, b) => a - b);
  const q = (p) => latencies[Math.min(latencies.length - 1, Math.floor(p * latencies.length))];
  const result = { seconds: elapsed, clients, requests, failed: failures.length, decisions, lost,
                   requests_per_s: requests / elapsed, latency_ms: { p50: q(0.5), p95: q(0.95), p99: q(0.99), max: latencies[latencies.length - 1] } };
  console.log(JSON.stringify(result));
  if (jsonOut) fs.writeFileSync(jsonOut, JSON.stringify(result, null, 2) + '\n');
} catch (e) {
  failed = true;
  console.error(`FAILED: ${e.stack || e}`);
  await server.stop().catch(() => {});
}
process.exit(failed ? 1 : 0);
