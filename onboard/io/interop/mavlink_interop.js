// SPDX-License-Identifier: MIT
// MAVLink interop against node-mavlink (an implementation nobody here wrote).
//   node mavlink_interop.js crc  <mavlink_peer>  our CRC_EXTRA and lengths == node-mavlink's
//   node mavlink_interop.js ours <mavlink_peer>  frames we encode: node-mavlink accepts every one
//                                                (CRC), and decodes fields equal to ours
//   node mavlink_interop.js node <mavlink_peer>  frames node-mavlink encodes (plain and signed):
//                                                we decode each with equal fields
//   node mavlink_interop.js signing <mavlink_peer>  a signed session: node-mavlink's signed
//                                                commands (strictly increasing timestamps) verify
//                                                with us, a replayed, unsigned, foreign-key and
//                                                stale one are refused each with its verdict; our
//                                                signed frames match node-mavlink's signature
// Exit status 0 on success; every mismatch is printed.
'use strict';
const { execFileSync } = require('node:child_process');
let mavlink;
try {
  mavlink = require('node-mavlink');
} catch (e) {
  console.error('node-mavlink is not installed: run ./dock deps (npm ci in onboard/io/interop)');
  process.exit(1);
}
const { minimal, common, MavLinkProtocolV2, MavLinkPacketSplitter, MavLinkPacketParser,
  MavLinkPacketSignature } = mavlink;

const REGISTRY = { ...minimal.REGISTRY, ...common.REGISTRY };
const [mode, tool] = process.argv.slice(2);
if (!mode || !tool) {
  console.error('usage: node mavlink_interop.js crc|ours|node <path to mavlink_peer>');
  process.exit(2);
}
let failures = 0;
function fail(msg) {
  failures++;
  console.error('MISMATCH: ' + msg);
}
function run(args, input) {
  return execFileSync(tool, args, { input, encoding: 'utf8', maxBuffer: 1 << 24 })
    .trim().split('\n').filter(l => l.length > 0).map(l => JSON.parse(l));
}

// Compares one field of node-mavlink's decoded instance with our JSON value.
function sameField(field, theirs, ours) {
  const t = field.type;
  if (t === 'float') return Math.fround(Number(ours)) === theirs;
  if (t === 'double') return Number(ours) === theirs;
  if (t === 'float[]') {
    return Array.isArray(ours) && ours.length === field.length &&
      ours.every((v, i) => Math.fround(Number(v)) === theirs[i]);
  }
  if (t === 'int64_t' || t === 'uint64_t') return String(theirs) === String(ours);
  if (t === 'char[]') return theirs === ours;
  return Number(ours) === Number(theirs);
}

function compareFields(what, clazz, theirs, ours) {
  for (const f of clazz.FIELDS) {
    if (!(f.source in ours)) {
      fail(`${what}: field ${f.source} missing on our side`);
      continue;
    }
    if (!sameField(f, theirs[f.name], ours[f.source])) {
      fail(`${what}: ${clazz.MSG_NAME}.${f.source} node=${theirs[f.name]} ours=${JSON.stringify(ours[f.source])}`);
    }
  }
  if (Object.keys(ours).length !== clazz.FIELDS.length) {
    fail(`${what}: ${clazz.MSG_NAME} has ${clazz.FIELDS.length} fields in node-mavlink, ${Object.keys(ours).length} on our side`);
  }
}

function nodeDecode(buffers) {
  return new Promise((resolve) => {
    const splitter = new MavLinkPacketSplitter();
    const parser = new MavLinkPacketParser();
    const packets = [];
    splitter.pipe(parser);
    parser.on('data', p => packets.push(p));
    parser.on('end', () => resolve({ packets, splitter }));
    for (const b of buffers) splitter.write(b);
    splitter.end();
  });
}

// Deterministic values (xorshift32) so a failure reproduces.
let state = 0x2026cafe;
function rnd() {
  state ^= state << 13; state >>>= 0;
  state ^= state >>> 17;
  state ^= state << 5; state >>>= 0;
  return state;
}
function valueFor(f) {
  switch (f.type) {
    case 'uint8_t': case 'uint8_t_mavlink_version': return rnd() & 0xff;
    case 'int8_t': return (rnd() & 0xff) - 128;
    case 'uint16_t': return rnd() & 0xffff;
    case 'int16_t': return (rnd() & 0xffff) - 32768;
    case 'uint32_t': return rnd();
    case 'int32_t': return rnd() | 0;
    case 'uint64_t': return (BigInt(rnd()) << 32n) | BigInt(rnd());
    case 'int64_t': return BigInt.asIntN(64, (BigInt(rnd()) << 32n) | BigInt(rnd()));
    case 'float': return Math.fround((rnd() / 4294967296 - 0.5) * 2000);
    case 'double': return (rnd() / 4294967296 - 0.5) * 2000;
    case 'float[]': return Array.from({ length: f.length }, () => Math.fround((rnd() / 4294967296 - 0.5) * 20));
    case 'char[]': {
      const n = 1 + (rnd() % f.length);
      let s = '';
      for (let i = 0; i < n; i++) s += String.fromCharCode(32 + (rnd() % 95));
      return s;
    }
    default: throw new Error('no generator for ' + f.type);
  }
}
function zeroFor(f) {
  if (f.type.endsWith('[]')) return f.type === 'char[]' ? '' : new Array(f.length).fill(0);
  if (f.type.includes('64')) return 0n;
  return 0;
}

async function main() {
  const ours = run(['crcextra']);
  if (mode === 'crc') {
    for (const m of ours) {
      const clazz = REGISTRY[m.msgid];
      if (!clazz) { fail(`msgid ${m.msgid} (${m.name}) unknown to node-mavlink`); continue; }
      if (clazz.MSG_NAME !== m.name) fail(`msgid ${m.msgid}: name ${m.name} vs ${clazz.MSG_NAME}`);
      if (clazz.MAGIC_NUMBER !== m.crc_extra) fail(`${m.name}: CRC_EXTRA ours ${m.crc_extra} node ${clazz.MAGIC_NUMBER}`);
      if (clazz.PAYLOAD_LENGTH !== m.max_len) fail(`${m.name}: length ours ${m.max_len} node ${clazz.PAYLOAD_LENGTH}`);
      const base = clazz.FIELDS.filter(f => !f.extension).reduce((a, f) => a + f.size * (f.length || 1), 0);
      if (base !== m.min_len) fail(`${m.name}: base length ours ${m.min_len} node ${base}`);
    }
    console.log(`crc: ${ours.length} messages checked`);
  } else if (mode === 'ours') {
    const frames = run(['encode']);
    const { packets, splitter } = await nodeDecode(frames.map(f => Buffer.from(f.hex, 'hex')));
    if (packets.length !== frames.length) fail(`node-mavlink accepted ${packets.length} of ${frames.length} frames`);
    if (splitter.invalidPackages !== 0) fail(`node-mavlink rejected ${splitter.invalidPackages} frames (CRC)`);
    packets.forEach((p, i) => {
      const want = frames[i];
      if (!want) return;
      if (p.header.msgid !== want.msgid) { fail(`frame ${i}: msgid ${p.header.msgid} vs ${want.msgid}`); return; }
      if (p.header.sysid !== 1 || p.header.compid !== 191) fail(`frame ${i}: ids ${p.header.sysid}/${p.header.compid}`);
      if (p.header.seq !== (i & 0xff)) fail(`frame ${i}: seq ${p.header.seq}`);
      const clazz = REGISTRY[p.header.msgid];
      compareFields(`ours->node frame ${i}`, clazz, p.protocol.data(p.payload, clazz), want.fields);
    });
    console.log(`ours->node: ${frames.length} frames, ${packets.length} decoded by node-mavlink`);
  } else if (mode === 'node') {
    const proto = new MavLinkProtocolV2(1, 1);
    // node-mavlink's sign() only appends the signature: the header must carry the flag already.
    const signedProto = new MavLinkProtocolV2(1, 1, MavLinkProtocolV2.IFLAG_SIGNED);
    const sent = [];
    let seq = 0;
    for (const m of ours) {
      const clazz = REGISTRY[m.msgid];
      for (let k = 0; k < 4; k++) {
        const msg = new clazz();
        for (const f of clazz.FIELDS) msg[f.name] = (k === 3 && f.extension) ? zeroFor(f) : valueFor(f);
        const signed = (k === 2);
        let buf = (signed ? signedProto : proto).serialize(msg, seq++ & 0xff);
        if (signed) buf = signedProto.sign(buf, 3, MavLinkPacketSignature.key('airdock interop'), 1700000000000);
        sent.push({ clazz, msg, buf, signed });
      }
    }
    const got = run(['decode'], sent.map(s => s.buf.toString('hex')).join('\n') + '\n');
    if (got.length !== sent.length) fail(`we printed ${got.length} results for ${sent.length} frames`);
    sent.forEach((s, i) => {
      const g = got[i];
      if (!g) return;
      if (g.error) { fail(`node->ours frame ${i} (${s.clazz.MSG_NAME}): ${g.error}`); return; }
      if (g.msgid !== s.clazz.MSG_ID) fail(`node->ours frame ${i}: msgid ${g.msgid}`);
      if (g.signed !== s.signed) fail(`node->ours frame ${i}: signed flag ${g.signed}`);
      if (g.seq !== (i & 0xff) || g.sysid !== 1 || g.compid !== 1) fail(`node->ours frame ${i}: header`);
      compareFields(`node->ours frame ${i}`, s.clazz, s.msg, g.fields);
    });
    console.log(`node->ours: ${sent.length} frames (${sent.filter(s => s.signed).length} signed)`);
  } else if (mode === 'signing') {
    // The key as Mission Planner / node-mavlink derive it from a passphrase: SHA-256(passphrase).
    const key = MavLinkPacketSignature.key('airdock signing test');
    const other = MavLinkPacketSignature.key('someone else');
    const gcs = new MavLinkProtocolV2(255, 190, MavLinkProtocolV2.IFLAG_SIGNED);
    const plain = new MavLinkProtocolV2(255, 190);
    const epoch = MavLinkProtocolV2.SIGNATURE_START_TIME;  // ms, 2015-01-01
    const t0 = 1766000000000;  // ms (Unix): node-mavlink's timestamp argument
    const ts10us = (ms) => (ms - epoch) * 100;
    function command(cmd, p1) {
      const m = new common.CommandLong();
      m.targetSystem = 1; m.targetComponent = 191; m.command = cmd; m.param1 = p1;
      return m;
    }
    const frames = [], want = [];
    let seq = 0;
    // 20 signed commands, link 1, strictly increasing timestamps (1 ms apart).
    for (let i = 0; i < 20; i++) {
      frames.push(gcs.sign(gcs.serialize(command(i % 2 ? 191 : 300, i), seq++), 1, key, t0 + i));
      want.push('accepted');
    }
    frames.push(frames[5]); want.push('replayed (timestamp not newer than the stream\'s last)');
    frames.push(gcs.sign(gcs.serialize(command(300, 99), seq++), 1, key, t0 + 10));  // older, re-signed
    want.push('replayed (timestamp not newer than the stream\'s last)');
    frames.push(plain.serialize(command(300, 1), seq++)); want.push('unsigned');
    frames.push(gcs.sign(gcs.serialize(command(300, 2), seq++), 1, other, t0 + 30)); want.push('bad signature');
    // A new stream (link 2) 61 s older than the newest timestamp seen: stale; 59 s: accepted.
    frames.push(gcs.sign(gcs.serialize(command(300, 3), seq++), 2, key, t0 + 19 - 61000));
    want.push('stale (new stream more than 1 minute old)');
    frames.push(gcs.sign(gcs.serialize(command(300, 4), seq++), 3, key, t0 + 19 - 59000));
    want.push('accepted');
    const got = run(['verify', key.toString('hex'), String(ts10us(t0 - 1000))],
      frames.map(b => b.toString('hex')).join('\n') + '\n');
    if (got.length !== want.length) fail(`verify printed ${got.length} lines for ${want.length}`);
    want.forEach((w, i) => { if (!got[i] || got[i].verdict !== w) fail(`frame ${i}: ours ${JSON.stringify(got[i])}, want ${w}`); });
    // Ours -> node-mavlink: 10 signed frames, link 7, our signer's clock at a fixed timestamp:
    // each signature matches, timestamps from it, strictly increasing by 1.
    const ts = ts10us(t0);
    const ours = execFileSync(tool, ['sign', key.toString('hex'), '7', String(ts), '10'], { encoding: 'utf8' })
      .trim().split('\n').map(h => Buffer.from(h, 'hex'));
    let n = 0;
    const splitter = new MavLinkPacketSplitter();
    const parser = new MavLinkPacketParser();
    const packets = [];
    splitter.pipe(parser);
    parser.on('data', p => packets.push(p));
    for (const b of ours) splitter.write(b);
    await new Promise(r => setImmediate(r));
    if (packets.length !== 10) fail(`node-mavlink parsed ${packets.length} of our 10 signed frames`);
    packets.forEach((p, i) => {
      if (!p.signature) { fail(`our frame ${i}: no signature seen by node-mavlink`); return; }
      if (!p.signature.matches(key)) fail(`our frame ${i}: signature does not match`);
      if (p.signature.matches(other)) fail(`our frame ${i}: matches the wrong key`);
      if (p.signature.linkId !== 7) fail(`our frame ${i}: link id ${p.signature.linkId}`);
      if (p.signature.timestamp !== ts + i) fail(`our frame ${i}: timestamp ${p.signature.timestamp}`);
      n++;
    });
    console.log(`signing: ${want.length} node-mavlink frames judged (${want.filter(w => w === 'accepted').length} accepted, ` +
      `${want.length - want.filter(w => w === 'accepted').length} refused: replayed x2, unsigned, bad signature, stale); ` +
      `${n} of our signed frames verified by node-mavlink`);
  } else {
    console.error('unknown mode ' + mode);
    process.exit(2);
  }
  if (failures) {
    console.error(`${failures} mismatches`);
    process.exit(1);
  }
  console.log('OK');
}
main().catch(e => { console.error(e); process.exit(1); });
