// A Foxglove WebSocket client built on Foxglove's own libraries (@foxglove/ws-protocol, with
// @foxglove/rosmsg and @foxglove/rosmsg2-serialization decoding what arrives as the app does):
// connect, subscribe to every channel the server advertises, decode the messages, optionally try a
// service call and parameter requests, and print what happened as one JSON line.
//
//   node probe.js URL SECONDS [ACTIONS_JSON]
//
// ACTIONS_JSON: {"expect": [TOPICS], "call": {"service": NAME, "request": {...}},
//                "get_parameters": [NAMES], "set_parameters": [{"name": N, "value": V}]}
// Ends when every advertised channel (and every expected topic) has delivered a message and every
// action has an answer, or after SECONDS.
'use strict';

const { FoxgloveClient } = require('@foxglove/ws-protocol');
const { parse } = require('@foxglove/rosmsg');
const { MessageReader } = require('@foxglove/rosmsg2-serialization');
const WebSocket = require('ws');

const [url, seconds, actionsText] = process.argv.slice(2);
const actions = actionsText ? JSON.parse(actionsText) : {};
const out = {
  subprotocol: null, serverInfo: null, channels: {}, services: [], status: [], errors: [],
  closed: null, started_ms: Date.now(), resubscribed: [],
  call: null, parameters: {}, setParameters: null,
};
const readers = new Map();
const topicOfChannel = new Map();
const resubscribed = new Map(); // channel id: how often it was subscribed again
const RESUBSCRIBE_TRIES = 10;
const expect = actions.expect || [];
const pending = new Set(Object.keys(actions).filter((k) => k !== 'expect'));

const ws = new WebSocket(url, [FoxgloveClient.SUPPORTED_SUBPROTOCOL, 'foxglove.sdk.v1']);
const client = new FoxgloveClient({ ws });

function finish() {
  out.subprotocol = ws.protocol;
  process.stdout.write(JSON.stringify(out) + '\n');
  try { client.close(); } catch (e) { /* closed already */ }
  process.exit(0);
}

function maybeDone() {
  const all = Object.values(out.channels);
  const expected = expect.every((t) => out.channels[t] && out.channels[t].count > 0);
  if (all.length > 0 && all.every((c) => c.count > 0) && expected && pending.size === 0) finish();
}

setTimeout(finish, Number(seconds) * 1000);

client.on('unadvertise', (ids) => { out.unadvertised = (out.unadvertised || []).concat(ids); });
client.on('error', (e) => out.errors.push(String(e && e.message ? e.message : e)));
client.on('close', (e) => {
  out.closed = { code: e.code, reason: String(e.reason || ''), after_ms: Date.now() - out.started_ms };
});
client.on('serverInfo', (info) => {
  out.serverInfo = { name: info.name, capabilities: info.capabilities,
                     supportedEncodings: info.supportedEncodings || [] };
  if (actions.get_parameters) client.getParameters(actions.get_parameters, 'get');
  if (actions.set_parameters) client.setParameters(actions.set_parameters, 'set');
});
client.on('status', (s) => {
  out.status.push(s.message);
  // The SDK's server (foxglove-sdk 0.30) sends a channel's advertisement before it registers the
  // channel for the client (rust/foxglove/src/websocket/connected_client.rs, advertise_channels):
  // a client that subscribes at once can be told the channel is unknown. Subscribe again, a
  // little later each time, up to RESUBSCRIBE_TRIES times (on a loaded machine one retry came
  // too early too: a channel that delivered nothing in 90 s, 2026-12-25).
  const unknown = /Unknown channel ID: (\d+)/.exec(s.message);
  if (unknown) {
    const id = Number(unknown[1]);
    const tries = resubscribed.get(id) || 0;
    if (topicOfChannel.has(id) && tries < RESUBSCRIBE_TRIES) {
      resubscribed.set(id, tries + 1);
      out.resubscribed.push(topicOfChannel.get(id));
      setTimeout(() => client.subscribe(id), 100 * (tries + 1));
    }
  }
  // a server without the parameters capability answers parameter requests with a status
  if (/parameter/i.test(s.message)) {
    pending.delete('get_parameters');
    pending.delete('set_parameters');
    maybeDone();
  }
});
client.on('advertise', (channels) => {
  for (const ch of channels) {
    const entry = { schemaName: ch.schemaName, encoding: ch.encoding,
                    schemaEncoding: ch.schemaEncoding, count: 0, received: 0, fields: null,
                    error: null, channelId: ch.id, advertised: (out.channels[ch.topic] || {}).advertised || 0 };
    entry.advertised += 1;
    topicOfChannel.set(ch.id, ch.topic);
    out.channels[ch.topic] = entry;
    try {
      if (ch.encoding === 'cdr' && ch.schemaEncoding === 'ros2msg') {
        readers.set(ch.id, { topic: ch.topic,
                             reader: new MessageReader(parse(ch.schema, { ros2: true })) });
      } else {
        entry.error = `unexpected encoding ${ch.encoding} / ${ch.schemaEncoding}`;
      }
    } catch (e) {
      entry.error = `schema: ${e.message}`;
    }
    client.subscribe(ch.id);
  }
});
client.on('message', ({ subscriptionId, data }) => {
  // subscription ids are given in the order of the subscribe calls; find the channel by id
  const channelId = subscriptionIdToChannel.get(subscriptionId);
  const topic = topicOfChannel.get(channelId);
  if (topic !== undefined) out.channels[topic].received += 1;
  const r = readers.get(channelId);
  if (!r) return;
  const entry = out.channels[r.topic];
  try {
    const msg = r.reader.readMessage(new Uint8Array(data.buffer, data.byteOffset,
                                                    data.byteLength));
    entry.count += 1;
    if (entry.count === 1) entry.first_ms = Date.now() - out.started_ms;
    if (entry.fields === null) entry.fields = Object.keys(msg);
    if (r.topic === '/rotor/status' && entry.count === 1) entry.spool_speed_rpm = msg.spool_speed_rpm;
  } catch (e) {
    entry.error = `decode: ${e.message}`;
  }
  maybeDone();
});
client.on('advertiseServices', (services) => {
  for (const s of services) {
    out.services.push(s.name);
    if (actions.call && s.name === actions.call.service) {
      const data = new TextEncoder().encode(JSON.stringify(actions.call.request));
      client.sendServiceCallRequest({ serviceId: s.id, callId: 1, encoding: 'json', data });
    }
  }
});
client.on('serviceCallResponse', (r) => {
  out.call = { ok: true, response: JSON.parse(new TextDecoder().decode(r.data)) };
  pending.delete('call');
  maybeDone();
});
client.on('serviceCallFailure', (r) => {
  out.call = { ok: false, message: r.message };
  pending.delete('call');
  maybeDone();
});
client.on('parameterValues', (p) => {
  if (p.id === 'set') {
    out.setParameters = p.parameters;
    pending.delete('set_parameters');
  } else {
    for (const q of p.parameters) out.parameters[q.name] = q.value;
    pending.delete('get_parameters');
  }
  maybeDone();
});

// FoxgloveClient.subscribe returns the subscription id; keep the channel of each
const subscriptionIdToChannel = new Map();
const subscribe = client.subscribe.bind(client);
client.subscribe = (channelId) => {
  const id = subscribe(channelId);
  subscriptionIdToChannel.set(id, channelId);
  return id;
};
