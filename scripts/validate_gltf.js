#!/usr/bin/env node
// Runs the Khronos glTF validator (npm package gltf-validator) on each file:
//   NODE_PATH=DIR/node_modules node scripts/validate_gltf.js FILE.glb ...
// prints each file's error / warning / info counts and its messages; exits 1 when any file has an error.
'use strict';
const fs = require('fs');
const validator = require('gltf-validator');
(async () => {
  let failed = false;
  for (const file of process.argv.slice(2)) {
    const report = await validator.validateBytes(new Uint8Array(fs.readFileSync(file)), { maxIssues: 50 });
    const i = report.issues;
    console.log(`${file}: ${i.numErrors} errors, ${i.numWarnings} warnings, ${i.numInfos} infos, ${i.numHints} hints`);
    for (const m of i.messages) console.log(`  ${['error', 'warning', 'info', 'hint'][m.severity]} ${m.code} ${m.pointer || ''}: ${m.message}`);
    if (i.numErrors > 0) failed = true;
  }
  process.exit(failed ? 1 : 0);
})().catch((e) => { console.error(`validate_gltf: ${e.message || e}`); process.exit(2); });
