// Validates a glTF / glb file with the Khronos glTF-Validator (npm gltf-validator, which scripts/setup.sh installs
// into .tools/node_modules) and prints a summary and every issue of severity error or warning.
//   node scripts/validate_gltf.mjs FILE.glb
// Exit 0 when the report has no error, 1 when it has errors, 2 when the validator or the file is missing.
import { createRequire } from 'node:module';
import { readFileSync, existsSync } from 'node:fs';
import { dirname, join, basename } from 'node:path';
import { fileURLToPath } from 'node:url';

const root = join(dirname(fileURLToPath(import.meta.url)), '..');
const module = join(root, '.tools', 'node_modules', 'gltf-validator');
const file = process.argv[2];
if (!file) {
  console.error('usage: node scripts/validate_gltf.mjs FILE.glb');
  process.exit(2);
}
if (!existsSync(module)) {
  console.error(`validate_gltf: the validator is not installed (${module}): run scripts/setup.sh`);
  process.exit(2);
}
const validator = createRequire(import.meta.url)(module);
let bytes;
try {
  bytes = new Uint8Array(readFileSync(file));
} catch (e) {
  console.error(`validate_gltf: cannot read ${file}: ${e.message}`);
  process.exit(2);
}
const report = await validator.validateBytes(bytes, { uri: basename(file), maxIssues: 0 });
const issues = report.issues;
const severity = ['error', 'warning', 'info', 'hint'];
for (const m of issues.messages) {
  if (m.severity <= 1) console.log(`${severity[m.severity]}: ${m.code} ${m.pointer ?? ''}: ${m.message}`);
}
console.log(`${file}: ${issues.numErrors} errors, ${issues.numWarnings} warnings, ${issues.numInfos} infos, ` +
            `${issues.numHints} hints (glTF-Validator ${report.validatorVersion})`);
process.exit(issues.numErrors === 0 ? 0 : 1);
