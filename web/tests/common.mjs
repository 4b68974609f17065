// Shared by the browser test and the load test: arguments, and a `gmi serve` on a free loopback
// port (--port 0; the URL is read from its first line of output).
import { spawn } from 'node:child_process';

// --name value pairs -> { name: value }.
export function parseArgs(argv, required) {
  const out = {};
  for (let i = 0; i < argv.length; i += 2) {
    if (!argv[i].startsWith('--') || i + 1 >= argv.length) throw new Error(`bad argument ${argv[i]}`);
    out[argv[i].slice(2)] = argv[i + 1];
  }
  for (const r of required) if (!(r in out)) throw new Error(`missing --${r}`);
  return out;
}

export function startServer(gmi, model, extra = []) {
  return new Promise((resolve, reject) => {
    const proc = spawn(gmi, ['serve', model, '--port', '0', ...extra], { stdio: ['ignore', 'pipe', 'pipe'] });
    let out = '', err = '';
    const timer = setTimeout(() => { proc.kill('SIGKILL'); reject(new Error(`gmi serve did not start: ${out}${err}`)); }, 15000);
    proc.stderr.on('data', (d) => { err += d; });
    proc.stdout.on('data', (d) => {
      out += d;
      const m = out.match(/http:\/\/127\.0\.0\.1:(\d+)\//);
      if (m) {
        clearTimeout(timer);
        resolve({
          proc, url: m[0], port: Number(m[1]),
          output: () => out, errors: () => err,
          // Ctrl-C: the server must stop and exit 0.
          stop: () => new Promise((res) => {
            if (proc.exitCode !== null) { res(proc.exitCode); return; }
            const t = setTimeout(() => proc.kill('SIGKILL'), 5000);
            proc.on('exit', (code, signal) => { clearTimeout(t); res(signal ? signal : code); });
            proc.kill('SIGINT');
          }),
        });
      }
    });
    proc.on('exit', (code) => { clearTimeout(timer); reject(new Error(`gmi serve exited (${code}): ${out}${err}`)); });
  });
}

export function percentile(sorted, p) {
  if (!sorted.length) return NaN;
  return sorted[Math.min(sorted.length - 1, Math.floor(p * sorted.length))];
}

export async function post(url, body) {
  const res = await fetch(url, { method: 'POST', headers: { 'Content-Type': 'application/json' }, body: JSON.stringify(body) });
  return { status: res.status, json: await res.json() };
}

// A plain static file server (node:http) on a free loopback port: the page without gmi serve.
// GET and HEAD of files under `root`; 404 for anything else.
export async function startStatic(root) {
  const http = await import('node:http');
  const fs = await import('node:fs');
  const path = await import('node:path');
  const types = { '.html': 'text/html', '.js': 'text/javascript', '.mjs': 'text/javascript',
    '.css': 'text/css', '.wasm': 'application/wasm', '.json': 'application/json' };
  const base = path.resolve(root);
  const server = http.createServer((req, res) => {
    const url = new URL(req.url, 'http://x');
    let file = path.resolve(base, '.' + decodeURIComponent(url.pathname));
    if (file === base) file = path.join(base, 'index.html');
    if (!file.startsWith(base + path.sep) || !fs.existsSync(file) || !fs.statSync(file).isFile()) {
      res.writeHead(404).end();
      return;
    }
    res.writeHead(200, { 'Content-Type': types[path.extname(file)] ?? 'application/octet-stream' });
    if (req.method === 'HEAD') res.end();
    else fs.createReadStream(file).pipe(res);
  });
  await new Promise((resolve) => server.listen(0, '127.0.0.1', resolve));
  return { url: `http://127.0.0.1:${server.address().port}/`, close: () => new Promise((r) => server.close(r)) };
}
