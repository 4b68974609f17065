// Load test of gmi serve: --clients concurrent keep-alive clients send POST /api/synthesize at
// random control vectors inside the bounds for --seconds; every reply must be 200 with a motion
// (zero errors). Prints requests, throughput and the latency p50 / p99 / max.
//   node load.mjs --gmi build/release/apps/gmi/gmi --model reach.gmi [--seconds 3] [--clients 16]
import http from 'node:http';
import { parseArgs, startServer, percentile } from './common.mjs';

const args = parseArgs(process.argv.slice(2), ['gmi', 'model']);
const seconds = Number(args.seconds ?? 3), clients = Number(args.clients ?? 16);
const server = await startServer(args.gmi, args.model, ['--api-only', '--threads', String(args.threads ?? 8)]);
const model = await (await fetch(server.url + 'api/model')).json();
const agent = new http.Agent({ keepAlive: true, maxSockets: clients });

// A deterministic stream of controls (xorshift), so a failure can be replayed.
let seed = 12345;
function random() {
  seed ^= seed << 13; seed ^= seed >>> 17; seed ^= seed << 5;
  return ((seed >>> 0) % 1e6) / 1e6;
}

function request(control) {
  const body = JSON.stringify({ control });
  return new Promise((resolve) => {
    const t0 = performance.now();
    const req = http.request({ host: '127.0.0.1', port: server.port, path: '/api/synthesize', method: 'POST', agent,
      headers: { 'Content-Type': 'application/json', 'Content-Length': Buffer.byteLength(body) } }, (res) => {
      const chunks = [];
      res.on('data', (c) => chunks.push(c));
      res.on('end', () => {
        const ms = performance.now() - t0;
        let ok = res.statusCode === 200;
        if (ok) {
          try { ok = JSON.parse(Buffer.concat(chunks).toString()).frames > 0; } catch { ok = false; }
        }
        resolve({ ok, ms, status: res.statusCode });
      });
    });
    req.on('error', (e) => resolve({ ok: false, ms: performance.now() - t0, status: e.code }));
    req.end(body);
  });
}

const latencies = [];
const errors = [];
const end = performance.now() + seconds * 1000;
async function client() {
  while (performance.now() < end) {
    const c = model.lower.map((lo, d) => lo + random() * (model.upper[d] - lo));
    const r = await request(c);
    latencies.push(r.ms);
    if (!r.ok) errors.push({ control: c, status: r.status });
  }
}
const t0 = performance.now();
await Promise.all(Array.from({ length: clients }, client));
const wall = (performance.now() - t0) / 1000;
agent.destroy();
const code = await server.stop();
latencies.sort((a, b) => a - b);
console.log(`load: ${latencies.length} synthesize requests from ${clients} clients in ${wall.toFixed(2)} s ` +
  `(${(latencies.length / wall).toFixed(0)}/s), model N = ${model.samples}, ${errors.length} errors`);
console.log(`latency ms: p50 ${percentile(latencies, 0.5).toFixed(1)}  p99 ${percentile(latencies, 0.99).toFixed(1)}  max ${latencies[latencies.length - 1].toFixed(1)}`);
let failed = false;
if (errors.length) { console.error('errors (first 5):', JSON.stringify(errors.slice(0, 5))); failed = true; }
if (latencies.length < clients) { console.error('fewer requests than clients: the server did not keep up'); failed = true; }
if (code !== 0) { console.error(`gmi serve did not exit 0 on SIGINT: ${code}`); failed = true; }
process.exit(failed ? 1 : 0);
