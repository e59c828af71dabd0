// Validates one glTF file with the Khronos glTF validator (npm's gltf-validator, installed by
// scripts/fetch-gltf-validator.sh into CACHE, the folder it prints) and prints its whole report as
// JSON on stdout.
//   node validate-gltf.js CACHE FILE.glb
// Exit 0 when the report has no errors, 1 when it has, 2 when the file cannot be read or validated.
'use strict';
const fs = require('fs');
const path = require('path');

const [cache, file] = process.argv.slice(2);
if (!cache || !file) {
  console.error('usage: validate-gltf.js CACHE FILE.glb');
  process.exit(2);
}
const validator = require(path.join(path.resolve(cache), 'node_modules', 'gltf-validator'));
let bytes;
try {
  bytes = new Uint8Array(fs.readFileSync(file));
} catch (e) {
  console.error(`${file}: ${e.message}`);
  process.exit(2);
}
validator
  .validateBytes(bytes, {
    uri: path.basename(file),
    maxIssues: 0,  // every issue, not the first hundred
    // A .glb that facecap writes is self-contained; an external reference is read beside it.
    externalResourceFunction: (uri) => new Promise((resolve, reject) => {
      fs.readFile(path.resolve(path.dirname(file), decodeURIComponent(uri)), (err, data) =>
        err ? reject(err.toString()) : resolve(new Uint8Array(data)));
    }),
  })
  .then((report) => {
    console.log(JSON.stringify(report, null, 1));
    process.exit(report.issues.numErrors > 0 ? 1 : 0);
  })
  .catch((error) => {
    console.error(`${file}: the validator failed: ${error}`);
    process.exit(2);
  });
