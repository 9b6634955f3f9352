// Runs API calls through the WASM bundle's one export, `call`: reads
// [{op, input: {body, param, query}}] as JSON on stdin (the harness's
// CallInput), prints [{status, body}] as JSON on stdout, a CSV reply as a
// JSON string. Usage:
//   node tests/node/wasm-call.mjs web/src/pkg/gaitlab_wasm.js < calls.json
import { readFileSync } from 'node:fs';
import { pathToFileURL } from 'node:url';

const bundlePath = process.argv[2];
const wasm = await import(pathToFileURL(bundlePath).href);
wasm.initSync({ module: readFileSync(bundlePath.replace(/\.js$/, '_bg.wasm')) });

const parse = (text) => {
  try {
    return JSON.parse(text);
  } catch {
    return text;
  }
};

const calls = JSON.parse(readFileSync(0, 'utf8'));
const answers = calls.map(({ op, input }) => {
  try {
    return { status: 200, body: parse(wasm.call(op, input.body, input.param, input.query)) };
  } catch (thrown) {
    if (typeof thrown !== 'string') throw thrown;
    const problem = JSON.parse(thrown);
    return { status: problem.status, body: problem };
  }
});
process.stdout.write(JSON.stringify(answers));
