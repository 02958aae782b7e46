// Validates WGSL files with Dawn's Tint, as a browser's WebGPU would: the whole WGSL spec,
// uniformity analysis included (naga does not enforce it). No GPU is needed: Dawn's null
// backend compiles shaders without running them. Prints each message as FILE:LINE:COLUMN and
// exits 1 where any file has an error.
import { create, globals } from 'webgpu';
import { readFileSync } from 'node:fs';

Object.assign(globalThis, globals);
const gpu = create(['backend=null']);
const adapter = await gpu.requestAdapter();
if (!adapter) {
  console.log('no adapter on the null backend');
  process.exit(2);
}
const device = await adapter.requestDevice();
let failed = false;
for (const file of process.argv.slice(2)) {
  const code = readFileSync(file, 'utf8');
  device.pushErrorScope('validation');
  const module = device.createShaderModule({ code });
  const info = await module.getCompilationInfo();
  const scoped = await device.popErrorScope();
  for (const message of info.messages) {
    console.log(`${file}:${message.lineNum}:${message.linePos}: ${message.type}: ${message.message}`);
    failed ||= message.type === 'error';
  }
  if (scoped && !info.messages.some((message) => message.type === 'error')) {
    console.log(`${file}: ${scoped.message}`);
    failed = true;
  }
}
// Dawn's threads would keep node alive.
process.exit(failed ? 1 : 0);
