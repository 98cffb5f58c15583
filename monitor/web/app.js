// The FDI dashboard (docs/dashboard.md): read-only, live over the WebSocket /ws of the
// fdi-monitor that serves this page. Plain JS, nothing loaded from anywhere else.
'use strict';
(() => {
  const STALE_MS = 3000;        // no health and no heartbeat for this long: stale
  const BACKOFF_MIN_MS = 250;   // reconnect: 250 ms, doubling, at most 2 s
  const BACKOFF_MAX_MS = 2000;
  const HISTORY_NS = 60e9;      // the chart's window
  const MAX_LOG = 200;

  const groups = new Map();     // group id -> its model and its card
  let ws = null;
  let connected = false;
  let everConnected = false;
  let connections = 0;
  let backoffMs = BACKOFF_MIN_MS;
  let reconnectAtMs = 0;
  let lastFeedMs = 0;           // Date.now() of the last snapshot, health or heartbeat
  let domain = null;
  let serverNowNs = 0;          // the monitor's clock (ns), the chart's time base
  let serverNowAtMs = 0;        // Date.now() when serverNowNs was taken
  let renderTimer = null;

  // ---- formatting ----
  const pad = (n, w) => String(n).padStart(w, '0');
  function clock(ms, withMs) {
    const d = new Date(ms);
    const s = `${pad(d.getHours(), 2)}:${pad(d.getMinutes(), 2)}:${pad(d.getSeconds(), 2)}`;
    return withMs ? `${s}.${pad(d.getMilliseconds(), 3)}` : s;
  }
  const nsToMs = (ns) => Number(ns) / 1e6;
  function num(v, digits = 4) {
    if (v === null || v === undefined || Number.isNaN(Number(v))) return '—';
    const x = Number(v);
    if (x !== 0 && (Math.abs(x) >= 1e5 || Math.abs(x) < 1e-3)) return x.toExponential(digits - 1);
    return x.toPrecision(digits).replace(/(\.\d*?)0+$/, '$1').replace(/\.$/, '');
  }
  const sensor = (channelId) => `sensor ${Number(channelId) + 1}`;
  const shortChannelState = (s) => String(s || 'UNKNOWN').replace(/^CHANNEL_/, '');
  // the monitor's JSON names quantities as the IDL does, in lower case (angular_rate_deg_s)
  function unitOf(quantity) {
    const q = String(quantity || '').toUpperCase();
    if (q === 'ANGULAR_RATE_DEG_S') return 'deg/s';
    if (q === 'SPECIFIC_FORCE_M_S2') return 'm/s²';
    return '';
  }

  // ---- DOM helpers (text only: never HTML from the data) ----
  function el(tag, attrs, ...children) {
    const e = document.createElement(tag);
    for (const [k, v] of Object.entries(attrs || {})) {
      if (k === 'class') e.className = v; else e.setAttribute(k, v);
    }
    for (const c of children) e.append(c);
    return e;
  }
  function setText(e, text) { if (e.textContent !== text) e.textContent = text; }
  function setAttr(e, name, value) { if (e.getAttribute(name) !== value) e.setAttribute(name, value); }

  // ---- the model ----
  function group(id) {
    let g = groups.get(id);
    if (!g) {
      g = { id, health: null, recovered: null, calibration: null, history: [], log: [], owner: '',
            stale: false, lastHealthMs: 0, signature: '' };
      g.card = buildCard(g);
      groups.set(id, g);
      const main = document.getElementById('groups');
      const after = [...groups.keys()].sort().find((k) => k > id);
      main.insertBefore(g.card.root, after ? groups.get(after).card.root : null);
      document.getElementById('empty').hidden = true;
    }
    return g;
  }

  function trimHistory(g) {
    if (!g.history.length) return;
    const newest = Math.max(serverNowNs, g.history[g.history.length - 1].t_ns);
    while (g.history.length && g.history[0].t_ns < newest - HISTORY_NS) g.history.shift();
  }

  function noteTime(ns) {
    if (typeof ns === 'number' && ns > serverNowNs) { serverNowNs = ns; serverNowAtMs = Date.now(); }
  }

  function onSnapshot(s) {
    for (const g of groups.values()) g.card.root.remove();
    groups.clear();
    if (s.domain !== undefined) domain = s.domain;
    noteTime(s.now_ns);
    for (const src of s.groups || []) {
      const g = group(String(src.group_id));
      g.health = src.health || null;
      g.recovered = src.recovered || null;
      g.calibration = src.calibration || null;
      g.history = Array.isArray(src.history) ? src.history.slice() : [];
      g.log = Array.isArray(src.log) ? src.log.slice(-MAX_LOG) : [];
      g.owner = src.owner || (g.health && g.health.from) || '';
      g.stale = !!src.stale;
      g.lastHealthMs = Date.now();
      trimHistory(g);
    }
    document.getElementById('empty').hidden = groups.size > 0;
    fed();
  }

  function sameList(a, b) {
    a = a || []; b = b || [];
    return a.length === b.length && a.every((v, i) => v === b[i]);
  }

  function onHealth(h) {
    const g = group(String(h.group_id));
    const prev = g.health;
    const t = h.received_ns || h.timestamp_ns;
    noteTime(h.received_ns);
    if (!prev || prev.state !== h.state || !sameList(prev.isolated_channels, h.isolated_channels)) {
      g.log.push({ t_ns: t, state: h.state, isolated_channels: h.isolated_channels || [] });
      if (g.log.length > MAX_LOG) g.log.shift();
    }
    g.health = h;
    if (h.from) g.owner = h.from;
    g.stale = h.state === 'STALE';
    g.lastHealthMs = Date.now();
    g.history.push({ t_ns: t, statistic: h.statistic, threshold: h.threshold });
    trimHistory(g);
    fed();
  }

  function onMessage(text) {
    let m;
    try { m = JSON.parse(text); } catch (e) { return; }  // not ours: ignored
    if (!m || typeof m !== 'object') return;
    switch (m.type) {
      case 'snapshot': case 'status': onSnapshot(m); break;
      case 'health': onHealth(m); break;
      case 'recovered': group(String(m.group_id)).recovered = m; noteTime(m.received_ns); break;
      case 'calibration': group(String(m.group_id)).calibration = m; noteTime(m.received_ns); break;
      case 'monitor':
        if (m.domain !== undefined) domain = m.domain;
        noteTime(m.now_ns);
        fed();
        break;
      default: return;
    }
    scheduleRender();
  }

  // ---- the connection ----
  function connect() {
    reconnectAtMs = 0;
    const proto = location.protocol === 'https:' ? 'wss://' : 'ws://';
    let sock;
    try { sock = new WebSocket(`${proto}${location.host}/ws`); } catch (e) { scheduleReconnect(); return; }
    ws = sock;
    sock.onopen = () => {
      connected = true; everConnected = true; connections += 1; backoffMs = BACKOFF_MIN_MS;
      render();
    };
    sock.onmessage = (ev) => { if (typeof ev.data === 'string') onMessage(ev.data); };
    sock.onclose = () => {
      if (ws !== sock) return;
      ws = null; connected = false;
      scheduleReconnect();
      render();
    };
    sock.onerror = () => {};  // onclose follows
  }
  function scheduleReconnect() {
    const delay = backoffMs;
    backoffMs = Math.min(backoffMs * 2, BACKOFF_MAX_MS);
    reconnectAtMs = Date.now() + delay;
    setTimeout(connect, delay);
  }

  // ---- rendering ----
  function buildCard(g) {
    const c = {};
    c.title = el('span', { class: 'gid' }, g.id);
    c.state = el('span', { class: 'state', 'data-role': 'state' });
    c.staleLabel = el('span', { class: 'stale-label', 'data-role': 'stale' });
    c.info = el('div', { class: 'info', 'data-role': 'info' });
    c.channels = el('ul', { class: 'channels', 'data-role': 'channels' });
    c.canvas = el('canvas', { class: 'chart', 'data-role': 'chart', width: '600', height: '170' });
    c.recovered = el('table', { 'data-role': 'recovered' });
    c.calibration = el('table', { 'data-role': 'calibration' });
    c.rejected = el('table', { 'data-role': 'rejected' });
    c.log = el('ol', { class: 'log', 'data-role': 'log' });
    c.root = el('article', { class: 'card', 'data-group': g.id, 'data-state': 'UNKNOWN', 'data-stale': 'false' },
      el('h2', {}, c.title, c.state, c.staleLabel),
      c.info,
      c.channels,
      el('h3', {}, 'Test statistic / threshold, last 60 s (log scale)'),
      c.canvas,
      el('div', { class: 'row' },
        el('section', {}, el('h3', {}, 'Recovered estimate'), c.recovered),
        el('section', {}, el('h3', {}, 'Calibration'), c.calibration),
        el('section', {}, el('h3', {}, 'Rejected samples'), c.rejected)),
      el('h3', {}, 'State changes and isolations'),
      c.log);
    return c;
  }

  function fillTable(table, rows) {
    // rows: [[cell, ...], ...]; a cell: string or {text, class}
    const sig = JSON.stringify(rows);
    if (table.dataset.sig === sig) return;
    table.dataset.sig = sig;
    table.replaceChildren(...rows.map((r) => el('tr', {}, ...r.map((cell) => {
      if (typeof cell === 'object' && cell !== null) return el('td', { class: cell.class || '' }, cell.text);
      return el('td', {}, String(cell));
    }))));
  }

  function maskSensors(mask) {
    const out = [];
    for (let i = 0; i < 32; i += 1) if ((Number(mask) >>> i) & 1) out.push(i + 1);
    return out;
  }

  function renderCard(g, pageStale) {
    const c = g.card;
    const h = g.health;
    const state = h ? String(h.state) : 'UNKNOWN';
    const stale = pageStale || g.stale || state === 'STALE';
    setAttr(c.root, 'data-state', state);
    setAttr(c.root, 'data-stale', stale ? 'true' : 'false');
    c.root.classList.toggle('stale', stale);
    setAttr(c.state, 'data-state', state);
    setText(c.state, state);
    let staleText = '';
    if (stale) {
      const since = pageStale ? lastFeedMs : g.lastHealthMs;
      staleText = since ? `STALE · no data since ${clock(since)}` : 'STALE · no data';
    }
    setText(c.staleLabel, staleText);

    const info = [];
    info.push(`owner ${g.owner || '—'}`);
    if (h) {
      info.push(`strategy ${h.strategy || '—'}${h.strategy_disabled ? ' (disabled)' : ''}`);
      if (h.strategy_error) info.push(`strategy error: ${h.strategy_error}`);
      const q = String(h.quantity || '').toUpperCase();
      if (q === 'ANGULAR_RATE_DEG_S') info.push('angular rate');
      else if (q === 'SPECIFIC_FORCE_M_S2') info.push('specific force');
      if (h.can_detect === false) info.push('cannot detect (too few channels)');
      info.push(`epoch ${h.last_epoch}`);
      if (h.gdop !== undefined) info.push(`GDOP ${num(h.gdop, 3)}`);
      if (state === 'ISOLATED' && h.isolation_delay_s !== null && h.isolation_delay_s !== undefined)
        info.push(`isolated after ${num(h.isolation_delay_s, 3)} s`);
      if (h.fault && h.fault.fault_class && h.fault.fault_class !== 'none' && h.fault.channel_id >= 0)
        info.push(`fault ${h.fault.fault_class} on ${sensor(h.fault.channel_id)}`);
    }
    setText(c.info, info.filter(Boolean).join(' · '));

    // the channels: "sensor N STATE", one element each
    const chans = h && Array.isArray(h.channels) ? h.channels : [];
    const sig = JSON.stringify(chans.map((ch) => [ch.channel_id, ch.state, ch.reason_mask, ch.rejected_samples]));
    if (sig !== g.signature) {
      g.signature = sig;
      c.channels.replaceChildren(...chans.map((ch) => {
        const li = el('li', { 'data-channel': String(ch.channel_id), 'data-state': 'CHANNEL_' + shortChannelState(ch.state) },
          `${sensor(ch.channel_id)} ${shortChannelState(ch.state)}`);
        li.title = `reason mask 0x${Number(ch.reason_mask || 0).toString(16)}, ${ch.rejected_samples || 0} samples rejected, last epoch ${ch.last_epoch}`;
        return li;
      }));
    }

    const r = g.recovered;
    if (r && Array.isArray(r.estimate)) {
      const u = unitOf(r.quantity);
      const used = maskSensors(r.channels_used_mask);
      fillTable(c.recovered, [
        ['x', { text: num(r.estimate[0], 5), class: 'num' }, u],
        ['y', { text: num(r.estimate[1], 5), class: 'num' }, u],
        ['z', { text: num(r.estimate[2], 5), class: 'num' }, u],
        ['GDOP', { text: num(r.gdop, 3), class: 'num' }, ''],
        ['from', used.length ? `sensors ${used.join(', ')}` : '—', ''],
      ]);
    } else {
      fillTable(c.recovered, [['—']]);
    }

    const cal = g.calibration;
    if (cal && Array.isArray(cal.items) && cal.items.length) {
      fillTable(c.calibration, cal.items.map((it) => {
        const about = it.channel_id >= 0 ? sensor(it.channel_id) : (it.unit_id >= 0 ? `unit ${Number(it.unit_id) + 1}` : '');
        const sigma = it.sigma ? `± ${num(it.sigma, 2)}` : '(σ not known)';
        return [it.name, about, { text: num(it.value, 4), class: 'num' }, sigma];
      }));
    } else {
      fillTable(c.calibration, [[cal ? `none (${cal.state || '—'})` : '—']]);
    }

    const rej = h && h.rejected ? h.rejected : null;
    if (rej) {
      fillTable(c.rejected, Object.entries(rej).map(([k, v]) =>
        [k.replace(/_/g, ' '), { text: String(v), class: Number(v) ? 'num nonzero' : 'num' }]));
    } else {
      fillTable(c.rejected, [['—']]);
    }

    const logSig = `${g.log.length}:${g.log.length ? g.log[g.log.length - 1].t_ns : 0}`;
    if (c.log.dataset.sig !== logSig) {
      c.log.dataset.sig = logSig;
      c.log.replaceChildren(...g.log.slice().reverse().map((e) => {
        const iso = (e.isolated_channels || []).map(sensor);
        const text = ` ${e.state}${iso.length ? ` · ${iso.join(', ')} isolated` : ''}`;
        return el('li', { 'data-state': String(e.state) }, el('time', {}, clock(nsToMs(e.t_ns), true)), text);
      }));
    }
    drawChart(c.canvas, g, stale);
  }

  function drawChart(canvas, g, stale) {
    const dpr = window.devicePixelRatio || 1;
    const cssW = canvas.clientWidth || 600;
    const cssH = canvas.clientHeight || 170;
    const W = Math.round(cssW * dpr);
    const H = Math.round(cssH * dpr);
    if (canvas.width !== W) canvas.width = W;
    if (canvas.height !== H) canvas.height = H;
    const ctx = canvas.getContext('2d');
    ctx.setTransform(dpr, 0, 0, dpr, 0, 0);
    ctx.clearRect(0, 0, cssW, cssH);
    const left = 46; const right = 22; const top = 10; const bottom = 22;
    const pw = cssW - left - right; const ph = cssH - top - bottom;
    const live = connected && !stale;
    const tEnd = serverNowNs + (live ? (Date.now() - serverNowAtMs) * 1e6 : 0);
    const tStart = tEnd - HISTORY_NS;
    const pts = g.history.filter((p) => p.t_ns >= tStart);
    let lo = Infinity; let hi = -Infinity;
    for (const p of pts) {
      for (const v of [p.statistic, p.threshold]) {
        if (typeof v === 'number' && v > 0) { lo = Math.min(lo, v); hi = Math.max(hi, v); }
      }
    }
    ctx.font = '11px system-ui, sans-serif';
    ctx.fillStyle = '#66707c';
    if (!(lo < Infinity)) {
      ctx.fillText('no statistic yet', left + 8, top + 16);
      return;
    }
    let d0 = Math.floor(Math.log10(lo)); let d1 = Math.ceil(Math.log10(hi));
    if (d1 <= d0) d1 = d0 + 1;
    const x = (t) => left + ((t - tStart) / HISTORY_NS) * pw;
    const y = (v) => top + ph - ((Math.log10(v) - d0) / (d1 - d0)) * ph;
    // grid: decades, and every 10 s
    ctx.strokeStyle = '#e3e6ea'; ctx.lineWidth = 1;
    ctx.textAlign = 'right'; ctx.textBaseline = 'middle';
    for (let d = d0; d <= d1; d += 1) {
      const yy = Math.round(y(10 ** d)) + 0.5;
      ctx.beginPath(); ctx.moveTo(left, yy); ctx.lineTo(left + pw, yy); ctx.stroke();
      ctx.fillText(`1e${d}`, left - 4, yy);
    }
    ctx.textAlign = 'center'; ctx.textBaseline = 'top';
    for (let s = 0; s <= 60; s += 10) {
      const xx = Math.round(left + (s / 60) * pw) + 0.5;
      ctx.beginPath(); ctx.moveTo(xx, top); ctx.lineTo(xx, top + ph); ctx.stroke();
      ctx.fillText(s === 60 ? 'now' : `-${60 - s} s`, xx, top + ph + 6);
    }
    const line = (key, colour, dash) => {
      ctx.strokeStyle = colour; ctx.lineWidth = 1.5; ctx.setLineDash(dash);
      ctx.beginPath();
      let pen = false;
      for (const p of pts) {
        const v = p[key];
        if (typeof v !== 'number' || !(v > 0)) { pen = false; continue; }
        const xx = x(p.t_ns); const yy = y(v);
        if (pen) ctx.lineTo(xx, yy); else ctx.moveTo(xx, yy);
        pen = true;
      }
      ctx.stroke();
      ctx.setLineDash([]);
    };
    line('threshold', '#c5221f', [5, 4]);
    line('statistic', stale ? '#7d8590' : '#1a5fb4', []);
    ctx.textAlign = 'left'; ctx.textBaseline = 'top';
    ctx.fillStyle = '#1a5fb4'; ctx.fillText('statistic', left + 6, top + 2);
    ctx.fillStyle = '#c5221f'; ctx.fillText('threshold', left + 64, top + 2);
  }

  function render() {
    renderTimer = null;
    const now = Date.now();
    const pageStale = !connected || !lastFeedMs || now - lastFeedMs > STALE_MS;
    const conn = document.getElementById('conn');
    let mode; let text;
    const since = lastFeedMs ? ` · no data since ${clock(lastFeedMs)}` : '';
    if (connected && !pageStale) { mode = 'live'; text = 'live'; }
    else if (connected) { mode = 'stale'; text = `STALE${since}`; }
    else if (!everConnected) { mode = 'connecting'; text = 'connecting…'; }
    else {
      mode = 'disconnected';
      const wait = reconnectAtMs ? Math.max(0, reconnectAtMs - now) / 1000 : 0;
      text = `disconnected · reconnecting${wait ? ` in ${wait.toFixed(1)} s` : ''}${since}`;
    }
    setAttr(conn, 'data-conn', mode);
    setAttr(conn, 'data-connections', String(connections));
    setText(conn, text);
    setText(document.getElementById('domain'), domain === null ? '' : `DDS domain ${domain}`);
    setText(document.getElementById('feed'), lastFeedMs ? `last data ${clock(lastFeedMs, true)}` : '');
    for (const g of groups.values()) renderCard(g, pageStale);
  }
  function scheduleRender() {
    if (renderTimer === null) renderTimer = setTimeout(render, 100);
  }
  let staleTimer = null;  // renders the moment the data turns stale (not up to a tick later)
  function fed() {
    lastFeedMs = Date.now();
    clearTimeout(staleTimer);
    staleTimer = setTimeout(render, STALE_MS + 20);
  }

  setInterval(render, 500);  // the clock moves, data ages
  connect();
  render();
})();
