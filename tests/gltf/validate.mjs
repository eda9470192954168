// Validates glTF binaries with the Khronos glTF-Validator (npm
// `gltf-validator`): `node tests/gltf/validate.mjs FILE...`. Prints each
// report's summary and exits 1 if any file has an error.
import { readFileSync } from "node:fs";
import { createRequire } from "node:module";

const require = createRequire(process.env.GLTF_VALIDATOR_DIR + "/");
const validator = require("gltf-validator");
let failed = false;
for (const file of process.argv.slice(2)) {
  const report = await validator.validateBytes(new Uint8Array(readFileSync(file)));
  const { numErrors, numWarnings, numInfos } = report.issues;
  console.log(`${file}: ${numErrors} errors, ${numWarnings} warnings, ${numInfos} infos`);
  for (const m of report.issues.messages) {
    if (m.severity <= 1) console.log(`  ${m.severity === 0 ? "error" : "warning"} ${m.code} at ${m.pointer}: ${m.message}`);
  }
  if (numErrors > 0) failed = true;
}
process.exit(failed ? 1 : 0);
