// Validates a .glb/.gltf with the Khronos glTF validator and prints one JSON
// line: {"errors": N, "warnings": N, "messages": [...errors...]}. Exit 0 only
// when there are no errors.
import { readFileSync } from 'node:fs';
import validator from 'gltf-validator';

const path = process.argv[2];
const report = await validator.validateBytes(new Uint8Array(readFileSync(path)), {
  uri: path,
  maxIssues: 1000,
});
const errors = report.issues.messages.filter((m) => m.severity === 0);
console.log(JSON.stringify({
  errors: report.issues.numErrors,
  warnings: report.issues.numWarnings,
  infos: report.issues.numInfos,
  messages: errors.slice(0, 20),
}));
process.exit(report.issues.numErrors === 0 ? 0 : 1);
