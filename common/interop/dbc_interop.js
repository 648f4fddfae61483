// SPDX-License-Identifier: MIT
// DBC interop: common/gatecan.dbc read by candied (an npm DBC parser nobody here wrote), its
// decodes compared with ours on the golden vectors.
//   node dbc_interop.js GATECAN_DBC GOLDEN_VECTORS
// For every message of the DBC: each signal of the protocol is there (none silently dropped, as
// an exponent-form factor once made a parser do), with its start bit, length, sign and factor.
// For every good golden frame: candied's raw value of every signal equals the value in our
// canonical text (the E2E header signals too), the physical value is raw x factor, and every
// enumeration value decodes to its VAL_ name. Exit status 0 on success; every mismatch printed.
'use strict';
const fs = require('node:fs');
let candied;
try {
  candied = require('candied');
} catch (e) {
  console.error('candied is not installed: run ./dock deps (npm ci in common/interop)');
  process.exit(1);
}
const { Dbc, Can } = candied;

const [dbcPath, vectorsPath] = process.argv.slice(2);
if (!dbcPath || !vectorsPath) {
  console.error('usage: node dbc_interop.js GATECAN_DBC GOLDEN_VECTORS');
  process.exit(2);
}
let failures = 0;
let checks = 0;
function expect(ok, msg) {
  checks++;
  if (!ok) {
    failures++;
    console.error('MISMATCH: ' + msg);
  }
}

const dbcText = fs.readFileSync(dbcPath, 'utf8');
const data = new Dbc().load(dbcText);
const can = new Can();
can.database = data;

// Every SG_ line of the file must be a signal of the parsed database.
const byId = new Map();
for (const [, m] of data.messages) byId.set(m.id, m);
let currentId = null;
let sgLines = 0;
for (const line of dbcText.split('\n')) {
  const bo = line.match(/^BO_ (\d+) (\w+): (\d+) (\w+)/);
  if (bo) {
    currentId = Number(bo[1]);
    const m = byId.get(currentId);
    expect(m !== undefined && m.name === bo[2] && m.dlc === Number(bo[3]),
      'message ' + bo[2] + ' parsed with its ID and DLC');
    continue;
  }
  const sg = line.match(/^ SG_ (\w+) : (\d+)\|(\d+)@1([+-]) \(([0-9.]+),0\)/);
  if (sg) {
    sgLines++;
    const m = byId.get(currentId);
    const s = m && m.signals.get(sg[1]);
    expect(s !== undefined, 'signal ' + sg[1] + ' of message ' + currentId + ' parsed');
    if (s) {
      expect(s.startBit === Number(sg[2]) && s.length === Number(sg[3]),
        sg[1] + ': start bit / length');
      expect(s.signed === (sg[4] === '-'), sg[1] + ': sign');
      expect(s.factor === Number(sg[5]), sg[1] + ': factor ' + s.factor + ' vs ' + sg[5]);
    }
  }
  expect(!/SG_.*[0-9]e[-+]?[0-9]/.test(line), 'no exponent-form number: ' + line);
}
expect(sgLines > 40, 'the DBC has its signals (' + sgLines + ')');

// The golden vectors: good frames only ("FRAME  TEXT").
const vectors = fs.readFileSync(vectorsPath, 'utf8').split('\n')
  .filter(l => l.length > 0 && !'#@!~'.includes(l[0]));
expect(vectors.length > 20, 'golden vectors read (' + vectors.length + ')');
for (const line of vectors) {
  const [frame, text] = line.split('  ');
  const [idHex, hex] = frame.split('#');
  const bytes = [];
  for (let i = 0; i < hex.length; i += 2) bytes.push(parseInt(hex.substr(i, 2), 16));
  const words = text.split(' ');
  const ours = new Map(words.slice(1).map(w => w.split('=')).map(([k, v]) => [k, Number(v)]));
  const decoded = can.decode(can.createFrame(parseInt(idHex, 16), bytes));
  expect(decoded && decoded.name === words[0], frame + ': decoded as ' + words[0]);
  if (!decoded) continue;
  const sigs = decoded.boundSignals;
  const msg = byId.get(parseInt(idHex, 16));
  expect(sigs.get('e2e_counter').rawValue === ours.get('counter'), frame + ': e2e_counter');
  expect(sigs.get('e2e_layout_version').rawValue === (bytes[1] >> 4), frame + ': layout version');
  expect(sigs.get('e2e_crc').rawValue === bytes[0], frame + ': e2e_crc');
  for (const [name, value] of ours) {
    if (name === 'counter' || name === 'freshness') continue;  // header; FV is not on the wire
    const b = sigs.get(name);
    expect(b !== undefined, frame + ': candied has signal ' + name);
    if (!b) continue;
    expect(b.rawValue === value, frame + ': ' + name + ' raw ' + b.rawValue + ' ours ' + value);
    const def = msg.signals.get(name);
    const phys = value * def.factor;
    if (def.valueTable && def.valueTable.size > 0) {
      const label = def.valueTable.get(value);
      expect(label !== undefined && b.physValue === label,
        frame + ': ' + name + '=' + value + ' names ' + label + ', candied says ' + b.physValue);
    } else {
      expect(Math.abs(b.value - phys) <= Math.abs(phys) * 1e-12 + 1e-12,
        frame + ': ' + name + ' physical ' + b.value + ' ours ' + phys);
    }
  }
  // Nothing decoded that our text does not have.
  for (const [name] of sigs) {
    if (name.startsWith('e2e_')) continue;
    expect(ours.has(name), frame + ': candied decoded an extra signal ' + name);
  }
}
console.log(checks + ' checks, ' + failures + ' mismatches');
process.exit(failures === 0 ? 0 : 1);
