// Runs the Khronos glTF validator on .glb/.gltf files and prints its report as JSON (one per
// file). Exit status 1 when any file has errors or warnings other than the codes named in
// --allow CODE,CODE (documented ones), 2 on a usage or read error.
import { readFile } from 'node:fs/promises';
import path from 'node:path';
import validator from 'gltf-validator';

const args = process.argv.slice(2);
let allowed = new Set();
const files = [];
for (let i = 0; i < args.length; ++i) {
  if (args[i] === '--allow') allowed = new Set((args[++i] ?? '').split(',').filter(Boolean));
  else files.push(args[i]);
}
if (files.length === 0) {
  console.error('usage: node validate_gltf.mjs [--allow CODE,...] FILE.glb...');
  process.exit(2);
}

let failed = false;
for (const file of files) {
  let bytes;
  try {
    bytes = new Uint8Array(await readFile(file));
  } catch (error) {
    console.error(`${file}: ${error.message}`);
    process.exit(2);
  }
  const report = await validator.validateBytes(bytes, {
    uri: path.basename(file),
    maxIssues: 100,
    externalResourceFunction: (uri) => readFile(path.resolve(path.dirname(file), decodeURIComponent(uri))).then((b) => new Uint8Array(b)),
  });
  const counted = report.issues.messages.filter((m) => m.severity <= 1 && !allowed.has(m.code));
  console.log(JSON.stringify({
    file,
    errors: report.issues.numErrors,
    warnings: report.issues.numWarnings,
    unexpected: counted.map((m) => `${m.code} ${m.pointer ?? ''}: ${m.message}`),
    info: report.info,
  }));
  if (counted.length > 0) failed = true;
}
process.exit(failed ? 1 : 0);
