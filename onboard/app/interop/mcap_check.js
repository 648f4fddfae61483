// SPDX-License-Identifier: MIT
// Reads an airdock MCAP with @mcap/core (Foxglove's reader, nobody here wrote it) both ways and
// compares it with the CSV the same run wrote:
//   node mcap_check.js onboard FILE.mcap RUN.csv     a dock_onboard / dock_replay flight
//   node mcap_check.js bench   FILE.mcap TRIAL.csv   a dock_bench trial (--mcap)
// 1. McapStreamReader (validates every CRC and the record order) over the whole file: message
//    counts per topic, DataEnd and Footer seen.
// 2. McapIndexedReader over a Node file handle (footer -> summary -> chunk indexes -> message
//    indexes): the same counts, equal to the Statistics record, every message in log-time order.
// 3. Against the CSV: one /mission (onboard) or /world (bench) message per CSV line at its time;
//    the numbers of every line equal (exact doubles) in /estimator, /mission (onboard) or in the
//    bench's channels; the Foxglove poses equal the CSV's positions.
// Exit status 0 when everything matches; each mismatch is printed.
'use strict';
const fs = require('node:fs');
let mcap;
try {
  mcap = require('@mcap/core');
} catch (e) {
  console.error('@mcap/core is not installed: run ./dock deps (npm ci in onboard/app/interop)');
  process.exit(1);
}
const { McapStreamReader, McapIndexedReader } = mcap;

const [mode, file, csvPath] = process.argv.slice(2);
if (!['onboard', 'bench'].includes(mode) || !file || !csvPath) {
  console.error('usage: node mcap_check.js onboard|bench FILE.mcap RUN.csv');
  process.exit(2);
}
let failures = 0;
function fail(msg) {
  if (failures < 30) console.error('MISMATCH: ' + msg);
  failures++;
}

// IReadable over a Node file handle: what McapIndexedReader reads through.
class FileReadable {
  constructor(handle) { this.handle = handle; }
  async size() { return BigInt((await this.handle.stat()).size); }
  async read(offset, length) {
    const buf = new Uint8Array(Number(length));
    let done = 0;
    while (done < buf.length) {
      const { bytesRead } = await this.handle.read(buf, done, buf.length - done, Number(offset) + done);
      if (bytesRead === 0) throw new Error(`short read at ${offset}`);
      done += bytesRead;
    }
    return buf;
  }
}

function readCsv(path) {
  const lines = fs.readFileSync(path, 'utf8').split('\n').filter(l => l.length > 0);
  const header = lines[0].split(',');
  return lines.slice(1).map(l => {
    const cells = l.split(',');
    const row = {};
    header.forEach((h, i) => { row[h] = cells[i]; });
    return row;
  }).filter(r => r[header[header.length - 1]] !== undefined);  // a line cut by a kill
}

const decoder = new TextDecoder();
function jsonOf(m) { return JSON.parse(decoder.decode(m.data)); }
// Our writer prints %.17g and the CSV prints %.17g (onboard) or %.4f (bench): both parse to the
// same double in JS exactly when the values are equal; JSON null stands for NaN.
function sameNumber(csvText, v) {
  const c = Number(csvText);
  if (Number.isNaN(c) || csvText === 'nan' || csvText === '-nan') return v === null;
  return v === c;
}

async function main() {
  // ---- 1. stream reader
  const bytes = fs.readFileSync(file);
  const stream = new McapStreamReader({ validateCrcs: true });
  stream.append(bytes);
  const streamTopics = new Map(), streamCount = new Map(), channelTopic = new Map();
  let sawDataEnd = false, sawFooter = false;
  const schemaIds = new Set();
  for (let r; (r = stream.nextRecord()) !== undefined;) {
    if (r.type === 'Schema') schemaIds.add(r.id);
    if (r.type === 'Channel') channelTopic.set(r.id, r.topic);
    if (r.type === 'Message') {
      const t = channelTopic.get(r.channelId);
      streamCount.set(t, (streamCount.get(t) || 0) + 1);
      if (!streamTopics.has(t)) streamTopics.set(t, []);
      streamTopics.get(t).push(r);
    }
    if (r.type === 'DataEnd') sawDataEnd = true;
    if (r.type === 'Footer') sawFooter = true;
  }
  if (!stream.done()) fail('stream reader: not done at the end of the file');
  if (!sawDataEnd || !sawFooter) fail('stream reader: no DataEnd or Footer');

  // ---- 2. indexed reader
  const handle = await fs.promises.open(file, 'r');
  const reader = await McapIndexedReader.Initialize({ readable: new FileReadable(handle) });
  const stats = reader.statistics;
  if (!stats) fail('indexed reader: no Statistics in the summary');
  if (reader.chunkIndexes.length === 0) fail('indexed reader: no chunk indexes');
  const indexedCount = new Map();
  let last = -1n, total = 0;
  for await (const m of reader.readMessages()) {
    const t = reader.channelsById.get(m.channelId).topic;
    indexedCount.set(t, (indexedCount.get(t) || 0) + 1);
    if (m.logTime < last) fail(`indexed reader: ${t} out of log-time order`);
    last = m.logTime;
    total++;
  }
  await handle.close();
  for (const [t, n] of streamCount) {
    if (indexedCount.get(t) !== n) fail(`${t}: stream reader ${n} messages, indexed ${indexedCount.get(t)}`);
    const ch = [...reader.channelsById.values()].find(c => c.topic === t);
    if (stats && ch && Number(stats.channelMessageCounts.get(ch.id)) !== n)
      fail(`${t}: Statistics says ${stats.channelMessageCounts.get(ch.id)}, read ${n}`);
  }
  if (stats && Number(stats.messageCount) !== total) fail(`Statistics ${stats.messageCount} messages, read ${total}`);
  const meta = [];
  for (const idx of reader.metadataIndexes) meta.push(idx.name);

  // ---- 3. against the CSV
  const rows = readCsv(csvPath);
  const byTime = (topic) => {
    const m = new Map();
    for (const r of streamTopics.get(topic) || []) m.set(r.logTime, jsonOf(r));
    return m;
  };
  let compared = 0;
  if (mode === 'onboard') {
    const mission = byTime('/mission'), est = byTime('/estimator');
    if ((streamCount.get('/mission') || 0) !== rows.length)
      fail(`/mission has ${streamCount.get('/mission')} messages, the CSV ${rows.length} lines`);
    for (const row of rows) {
      const t = BigInt(row.t_us) * 1000n;
      const m = mission.get(t), e = est.get(t);
      if (!m || !e) { fail(`t_us ${row.t_us}: no /mission or /estimator message`); continue; }
      if (m.phase !== row.phase) fail(`t_us ${row.t_us}: phase ${m.phase} vs ${row.phase}`);
      if (m.link !== row.link) fail(`t_us ${row.t_us}: link ${m.link} vs ${row.link}`);
      if (m.sent !== (row.sent === '1')) fail(`t_us ${row.t_us}: sent`);
      for (const [c, k] of [['p_n', 'p_n'], ['p_e', 'p_e'], ['p_d', 'p_d'], ['v_n', 'v_n'], ['v_e', 'v_e'],
        ['v_d', 'v_d'], ['yaw', 'yaw']])
        if (!sameNumber(row[c], e[k])) fail(`t_us ${row.t_us}: ${c} csv ${row[c]} mcap ${e[k]}`);
      for (const [c, k] of [['thrust', 'thrust'], ['qw', 'qw'], ['qz', 'qz']])
        if (Math.abs(Number(row[c]) - m[k]) > 5e-9 * Math.max(1, Math.abs(m[k])))  // CSV %.9g of a float
          fail(`t_us ${row.t_us}: ${c} csv ${row[c]} mcap ${m[k]}`);
      if (Number(row.bytes_out) !== m.bytes_out) fail(`t_us ${row.t_us}: bytes_out`);
      compared++;
    }
    // The follower pose at 50 Hz equals the estimate of the same tick.
    for (const p of streamTopics.get('/follower/pose') || []) {
      const e = est.get(p.logTime), j = jsonOf(p);
      if (!e || j.pose.position.x !== e.p_n || j.pose.position.z !== e.p_d || j.frame_id !== 'world_ned')
        fail(`/follower/pose at ${p.logTime} differs from /estimator`);
    }
    if (!meta.includes('airdock.config') || !meta.includes('airdock.time_link'))
      fail(`metadata ${meta}: want airdock.config and airdock.time_link`);
  } else {
    const world = byTime('/world');
    if ((streamCount.get('/world') || 0) !== rows.length)
      fail(`/world has ${streamCount.get('/world')} messages, the CSV ${rows.length} lines`);
    const channels = ['/world', '/estimator', '/planner', '/mission', '/gate'].map(t => [t, byTime(t)]);
    for (const row of rows) {
      const t = BigInt(Math.round(Number(row.t_s) * 1e6)) * 1000n;
      if (!world.get(t)) { fail(`t_s ${row.t_s}: no /world message`); continue; }
      const merged = {};
      for (const [, m] of channels) Object.assign(merged, m.get(t) || {});
      for (const [k, v] of Object.entries(row)) {
        if (k === 't_s') continue;
        if (k === 'phase') { if (merged.phase !== v) fail(`t_s ${row.t_s}: phase ${merged.phase} vs ${v}`); continue; }
        if (!(k in merged)) { fail(`t_s ${row.t_s}: column ${k} in no channel`); continue; }
        if (!sameNumber(v, merged[k])) fail(`t_s ${row.t_s}: ${k} csv ${v} mcap ${merged[k]}`);
      }
      compared++;
    }
    for (const p of streamTopics.get('/follower/pose') || []) {
      const w = world.get(p.logTime), j = jsonOf(p);
      if (!w || j.pose.position.x !== w.px || j.pose.position.y !== w.py) fail(`/follower/pose at ${p.logTime}`);
    }
  }
  const summary = [...streamCount.entries()].sort().map(([t, n]) => `${t} ${n}`).join(', ');
  console.log(`${file}: ${total} messages, ${schemaIds.size} schemas, ${reader.chunkIndexes.length} chunks; ` +
    `stream and indexed readers agree (${summary}); ${compared} CSV lines matched`);
  if (compared === 0) fail('no CSV line compared');
  if (failures) {
    console.error(`${failures} mismatches`);
    process.exit(1);
  }
  console.log('OK');
}
main().catch(e => { console.error(e); process.exit(1); });
