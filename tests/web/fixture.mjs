// Shared by the browser test and the load test: a workspace directory with a
// model library built from samples/models, a simulated scan of
// samples/scenes/pipe_rack.json, and `artisan serve` started on a free port.
import { execFileSync, spawn } from 'node:child_process';
import fs from 'node:fs';
import path from 'node:path';

export function env(name) {
  const v = process.env[name];
  if (!v) throw new Error(`${name} is not set (ctest sets it)`);
  return v;
}

/// Builds DIR/models.db (elbow, tee, flange), its library index, and the scan
/// DIR/scans/pipe_rack/scan.arimg (seed `seed`). Returns the paths.
export function makeWorkspace(dir, { seed = 1 } = {}) {
  const artisan = env('ARTISAN_BIN');
  const samples = env('ARTISAN_SAMPLES');
  fs.rmSync(dir, { recursive: true, force: true });
  fs.mkdirSync(path.join(dir, 'scans'), { recursive: true });
  const db = path.join(dir, 'models.db');
  const run = (...args) => execFileSync(artisan, args, { stdio: ['ignore', 'pipe', 'pipe'] });
  run('import', `${samples}/models/elbow.obj`, '--unit', 'mm', '--db', db, '-q');
  run('import', `${samples}/models/tee.off`, '--unit', 'cm', '--db', db, '-q');
  run('import', `${samples}/models/flange.ply`, '--unit', 'in', '--db', db, '-q');
  run('index', 'build', '--db', db, '-q');
  const out = path.join(dir, 'scans', 'pipe_rack');
  run('scan', `${samples}/scenes/pipe_rack.json`, '--db', db, '--out', out, '--frames', '3',
      '--seed', String(seed));
  return { artisan, db, workspace: path.join(dir, 'site.workspace'), scan: 'scans/pipe_rack/scan.arimg',
           truth: path.join(out, 'truth.json') };
}

/// Starts `artisan serve` on a free port; resolves to { url, stop() }.
export function startServer({ artisan, db, workspace }, extra = []) {
  return new Promise((resolve, reject) => {
    const child = spawn(artisan, ['serve', '--db', db, '--workspace', workspace, '--port', '0', '-q', ...extra],
                        { stdio: ['ignore', 'pipe', 'inherit'] });
    let out = '';
    child.stdout.on('data', (b) => {
      out += b;
      const m = out.match(/http:\/\/127\.0\.0\.1:(\d+)\//);
      if (m) resolve({
        url: `http://127.0.0.1:${m[1]}`, child,
        stop: () => new Promise((done) => { child.on('exit', done); child.kill('SIGTERM'); }),
      });
    });
    child.on('exit', (code) => reject(new Error(`artisan serve exited with ${code}: ${out}`)));
  });
}

export async function api(url, method, p, body) {
  const res = await fetch(`${url}/api/${p}`, {
    method, headers: method === 'POST' ? { 'Content-Type': 'application/json' } : {},
    body: body ? JSON.stringify(body) : undefined,
  });
  const data = await res.json();
  if (!res.ok) throw new Error(`${method} ${p}: ${res.status} ${data.error}`);
  return data;
}

export function check(ok, message) {
  if (!ok) throw new Error(message);
  console.log(`ok: ${message}`);
}
