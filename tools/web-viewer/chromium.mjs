// Debian's headless Chromium with software WebGL2 (SwiftShader through ANGLE:
// no GPU, no display), its own files kept in OUT (never in $HOME), and a
// static server on 127.0.0.1 (a port the system picks) answering from a
// function of the request's path. Shared by browser_check.mjs and
// cesium_check.mjs.
import { createServer } from 'node:http';
import { readFile, stat } from 'node:fs/promises';
import { join, normalize, extname } from 'node:path';
import puppeteer from 'puppeteer-core';

const types = { '.html': 'text/html', '.js': 'text/javascript', '.json': 'application/json', '.css': 'text/css',
                '.glb': 'model/gltf-binary', '.png': 'image/png', '.bin': 'application/octet-stream',
                '.wasm': 'application/wasm' };

export function chromiumFlags(width, height) {
  return ['--headless=new', '--no-sandbox', '--use-angle=swiftshader', '--enable-unsafe-swiftshader',
          '--ignore-gpu-blocklist', '--disable-dev-shm-usage', '--disable-breakpad', '--disable-crash-reporter',
          '--disable-background-networking', '--disable-component-update', `--window-size=${width},${height}`];
}

export async function launchChromium(out, width, height) {
  return puppeteer.launch({
    executablePath: process.env.CHROMIUM || '/usr/bin/chromium', args: chromiumFlags(width, height), headless: true,
    protocolTimeout: 600000,
    userDataDir: join(out, 'chromium-profile'),
    env: { ...process.env, HOME: join(out, 'home'), XDG_CONFIG_HOME: join(out, 'home/.config'),
           XDG_CACHE_HOME: join(out, 'home/.cache') },
    defaultViewport: { width: Number(width), height: Number(height) },
  });
}

// `fileFor(path)`: the file to answer with, a string to send as HTML, or null
// (404). Every path asked for is in `requests`, the missing ones in `missing`.
export async function serve(fileFor) {
  const requests = [], missing = [];
  const server = createServer(async (req, res) => {
    // The path alone ('//a' is a path here, not a host: 3d-tiles-renderer asks for '//content/...').
    const path = normalize('/' + decodeURIComponent(req.url.split('?')[0]).replace(/^\/+/, ''));
    requests.push(path);
    try {
      const f = fileFor(path);
      if (f && f.html !== undefined) {
        res.writeHead(200, { 'Content-Type': 'text/html' });
        res.end(f.html);
        return;
      }
      if (!f || !(await stat(f)).isFile()) throw new Error('not a file');
      res.writeHead(200, { 'Content-Type': types[extname(f)] || 'application/octet-stream' });
      res.end(await readFile(f));
    } catch {
      missing.push(path);
      res.writeHead(404);
      res.end();
    }
  });
  await new Promise((ok) => server.listen(0, '127.0.0.1', ok));
  return { server, requests, missing, origin: `http://127.0.0.1:${server.address().port}` };
}
