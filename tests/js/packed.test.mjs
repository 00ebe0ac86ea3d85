import assert from 'node:assert/strict';
import { mkdtempSync, rmSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import path from 'node:path';
import { pathToFileURL } from 'node:url';
import test from 'node:test';
import { packModule, unpack } from '../../www/ik/packed.js';

test('packed twins: every byte value survives a module round trip', async () => {
  const bytes = new Uint8Array(3 * 256 + 17);
  for (let i = 0; i < bytes.length; i++) bytes[i] = (i * 151) % 256;
  bytes.set([0x0a, 0x0d, 0x5c, 0x22, 0x00, 0x31, 0x27, 0x60, 0x24, 0x7b], 0); // escapes, then \0 before a digit
  const dir = mkdtempSync(path.join(tmpdir(), 'packed-'));
  try {
    const file = path.join(dir, 'bytes.js');
    writeFileSync(file, packModule(bytes));
    const { default: text } = await import(pathToFileURL(file).href);
    assert.deepEqual(unpack(text), bytes);
  } finally {
    rmSync(dir, { recursive: true });
  }
});

test('unpack rejects a character that is not a byte', () => {
  assert.throws(() => unpack('ab\u0100'), /character 2 is U\+100/);
});
