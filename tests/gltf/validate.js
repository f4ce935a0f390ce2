// Runs the Khronos glTF-Validator (npm gltf-validator, pinned in package-lock.json) on every .glb / .gltf file given
// or found (recursively) in the folders given. Prints one line per file; prints the validator's whole report for a
// file with any error or warning. Exits 1 when a file has an error or a warning, or when no file was found.
'use strict';
const fs = require('fs');
const path = require('path');
const validator = require('gltf-validator');

function collect(p, out) {
    const st = fs.statSync(p);
    if (st.isDirectory()) {
        for (const e of fs.readdirSync(p).sort()) collect(path.join(p, e), out);
    } else if (/\.(glb|gltf)$/i.test(p)) {
        out.push(p);
    }
}

async function main() {
    const files = [];
    for (const a of process.argv.slice(2)) collect(a, files);
    if (files.length === 0) {
        console.error('validate.js: no .glb or .gltf file found in ' + process.argv.slice(2).join(' '));
        return 1;
    }
    let bad = 0;
    for (const f of files) {
        const report = await validator.validateBytes(new Uint8Array(fs.readFileSync(f)), {
            uri: path.basename(f),
            maxIssues: 0,
            externalResourceFunction: (uri) => new Promise((resolve, reject) => {
                fs.readFile(path.resolve(path.dirname(f), decodeURIComponent(uri)), (err, data) => {
                    if (err) reject(err.toString()); else resolve(new Uint8Array(data));
                });
            }),
        });
        const i = report.issues;
        const ok = i.numErrors === 0 && i.numWarnings === 0;
        const size = fs.statSync(f).size;
        console.log(`${ok ? 'ok  ' : 'FAIL'} ${f} (${size} bytes): ${i.numErrors} errors, ${i.numWarnings} warnings, ` +
                    `${i.numInfos} infos, ${i.numHints} hints`);
        if (!ok) {
            bad++;
            console.log(JSON.stringify(report, null, 2));
        }
    }
    console.log(`Khronos glTF-Validator ${validator.version()}`);
    console.log(`glTF-Validator: ${files.length - bad} passed, ${bad} failed`);
    return bad === 0 ? 0 : 1;
}

main().then((rc) => process.exit(rc), (e) => { console.error(e); process.exit(1); });
