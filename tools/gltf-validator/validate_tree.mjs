// Validates every .glb under a folder (a 3D Tiles tileset) with the Khronos
// glTF validator, loading the external buffers and images each one names
// relative to itself. Prints one JSON line: {"files": N, "errors": N,
// "warnings": N, "failed": [{"file", "messages"}...]}; exit 0 only with no errors.
import { readFileSync, readdirSync, statSync } from 'node:fs';
import { join, dirname, resolve } from 'node:path';
import validator from 'gltf-validator';

const root = process.argv[2];
const files = [];
const walk = (d) => {
  for (const e of readdirSync(d)) {
    const p = join(d, e);
    if (statSync(p).isDirectory()) walk(p);
    else if (p.endsWith('.glb')) files.push(p);
  }
};
walk(root);
files.sort();
let errors = 0, warnings = 0;
const failed = [];
for (const file of files) {
  const report = await validator.validateBytes(new Uint8Array(readFileSync(file)), {
    uri: file,
    maxIssues: 200,
    externalResourceFunction: (uri) =>
      Promise.resolve(new Uint8Array(readFileSync(resolve(dirname(file), decodeURIComponent(uri))))),
  });
  errors += report.issues.numErrors;
  warnings += report.issues.numWarnings;
  if (report.issues.numErrors)
    failed.push({ file, messages: report.issues.messages.filter((m) => m.severity === 0).slice(0, 10) });
}
console.log(JSON.stringify({ files: files.length, errors, warnings, failed: failed.slice(0, 10) }));
process.exit(files.length > 0 && errors === 0 ? 0 : 1);
