// Open a bag's MCAP files as Foxglove does (@mcap/core's indexed reader, @mcap/support's
// decompression, @foxglove/rosmsg2-serialization from the file's own schemas) and say what a
// layout's panels would show: for every message path of every panel, the messages on its topic,
// how many values the path gives in the topic's last message, and whether some message gives it
// finite numbers (a plotted path: NaN is a gap in Foxglove's Plot). Prints one JSON line.
//
//   node check_bag.js LAYOUT.json FILE.mcap [FILE.mcap ...]
'use strict';

const fs = require('fs');
const { McapIndexedReader } = require('@mcap/core');
const { loadDecompressHandlers } = require('@mcap/support');
const { parse } = require('@foxglove/rosmsg');
const { MessageReader } = require('@foxglove/rosmsg2-serialization');

function readable(path) {
  const fd = fs.openSync(path, 'r');
  const size = fs.fstatSync(fd).size;
  return {
    size: async () => BigInt(size),
    read: async (offset, length) => {
      const buf = Buffer.alloc(Number(length));
      fs.readSync(fd, buf, 0, Number(length), Number(offset));
      return new Uint8Array(buf.buffer, buf.byteOffset, buf.byteLength);
    },
  };
}

// a message path as Foxglove's Plot and Raw Messages read it: /topic.field.sub[i] or [:] slices
function splitPath(path) {
  const dot = path.indexOf('.');
  return dot < 0 ? { topic: path, rest: '' } : { topic: path.slice(0, dot), rest: path.slice(dot) };
}

function evaluate(msg, rest) {
  let values = [msg];
  const tokens = rest.match(/\.[A-Za-z_][A-Za-z0-9_]*|\[[0-9:]*\]/g) || [];
  for (const tok of tokens) {
    const next = [];
    for (const v of values) {
      if (v === undefined || v === null) continue;
      if (tok.startsWith('.')) {
        next.push(v[tok.slice(1)]);
      } else if (tok === '[:]') {
        for (const x of v) next.push(x);
      } else {
        next.push(v[Number(tok.slice(1, -1))]);
      }
    }
    values = next;
  }
  return values;
}

function isNumeric(values) {
  return values.length > 0 && values.every((v) => typeof v === 'number' && Number.isFinite(v));
}

function panelPaths(config) {
  const paths = [];
  for (const p of config.paths || []) paths.push(p.value);
  if (config.xAxisVal === 'custom' && config.xAxisPath) paths.push(config.xAxisPath.value);
  if (config.topicPath) paths.push(config.topicPath);
  return paths;
}

async function main() {
  const [layoutFile, ...files] = process.argv.slice(2);
  const layout = JSON.parse(fs.readFileSync(layoutFile, 'utf8'));
  const decompressHandlers = await loadDecompressHandlers();
  const pathsByTopic = new Map(); // topic -> [{path, rest}] of every panel
  for (const config of Object.values(layout.configById)) {
    for (const path of panelPaths(config)) {
      const { topic, rest } = splitPath(path);
      if (!pathsByTopic.has(topic)) pathsByTopic.set(topic, []);
      pathsByTopic.get(topic).push({ path, rest });
    }
  }
  const numericSeen = new Set(); // paths some message gave finite numbers
  const last = new Map(); // topic -> last decoded message
  const counts = {};
  const metadata = {};
  const schemas = {};
  for (const file of files) {
    const reader = await McapIndexedReader.Initialize({ readable: readable(file),
                                                        decompressHandlers });
    for await (const m of reader.readMetadata()) metadata[m.name] = Object.fromEntries(m.metadata);
    const decoders = new Map();
    for (const [id, ch] of reader.channelsById) {
      const schema = reader.schemasById.get(ch.schemaId);
      schemas[ch.topic] = schema.name;
      const text = new TextDecoder().decode(schema.data);
      decoders.set(id, { topic: ch.topic, reader: new MessageReader(parse(text, { ros2: true })) });
    }
    for await (const m of reader.readMessages()) {
      const d = decoders.get(m.channelId);
      counts[d.topic] = (counts[d.topic] || 0) + 1;
      const msg = d.reader.readMessage(m.data);
      last.set(d.topic, msg);
      for (const { path, rest } of pathsByTopic.get(d.topic) || []) {
        if (rest && !numericSeen.has(path) && isNumeric(evaluate(msg, rest))) numericSeen.add(path);
      }
    }
  }
  const panels = {};
  for (const [id, config] of Object.entries(layout.configById)) {
    panels[id] = panelPaths(config).map((path) => {
      const { topic, rest } = splitPath(path);
      const msg = last.get(topic);
      if (!msg) return { path, messages: counts[topic] || 0, values: 0, numeric: false };
      const values = rest ? evaluate(msg, rest) : [msg];
      return { path, messages: counts[topic], values: values.length,
               numeric: numericSeen.has(path) };
    });
  }
  process.stdout.write(JSON.stringify({ metadata, counts, schemas, panels }) + '\n');
}

main().catch((e) => { process.stderr.write(String(e.stack || e) + '\n'); process.exit(1); });
