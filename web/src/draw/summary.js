// Each run's summary as a card: its summary.json (docs/outputs.md) — final and peak error,
// settling time and the threshold it refers to, decay rate, divergence, the network's and
// the drives' counts — and, when analyze's JSON is in the folder, the paper's certificates:
// the assumptions, the admissible sampling period T* against T0, the K-exponential bound.

function el(tag, attrs = {}, ...children) {
  const e = document.createElement(tag);
  for (const [k, v] of Object.entries(attrs)) {
    if (k === 'class') e.className = v;
    else if (k === 'style') e.style.cssText = v;
    else e.setAttribute(k, v);
  }
  for (const c of children) e.append(c instanceof Node ? c : document.createTextNode(String(c)));
  return e;
}

const num = (v, unit = '') => (v === null || v === undefined ? '—' : typeof v === 'number' ? `${v.toPrecision(4).replace(/\.?0+(e|$)/, '$1')}${unit}` : String(v));

function rows(table, pairs) {
  for (const [k, v, cls] of pairs) table.append(el('tr', cls ? { class: cls } : {}, el('th', {}, k), el('td', {}, v)));
}

function certificates(a) {
  const out = [];
  const A = a.assumptions ?? {};
  const pass = (x) => (x === undefined ? '—' : x ? 'holds' : 'fails');
  if (A.M) out.push(['Assumption 1 (M)', `${pass(A.M.pass)}, M = ${num(A.M.value)}`, A.M.pass ? '' : 'bad']);
  if (A.omega_bar) out.push(['Assumption 2 (ω̄)', `${pass(A.omega_bar.pass)}, ω̄ = ${num(A.omega_bar.value)}`, A.omega_bar.pass ? '' : 'bad']);
  if (A.mu) out.push(['Assumption 2 (PE μ)', `${pass(A.mu.pass)}, μ = ${num(A.mu.value)}`, A.mu.pass ? '' : 'bad']);
  if (A.spanning_tree) out.push(['Assumption 3 (tree)', pass(A.spanning_tree.pass), A.spanning_tree.pass ? '' : 'bad']);
  const s = a.sampling ?? null;
  if (s && s.T_star !== undefined)
    out.push(['T* (Theorem 3)', `${num(s.T_star, ' s')}, T0 = ${num(a.period, ' s')} ${s.T0_admissible ? 'admissible' : 'not admissible'}`,
      s.T0_admissible ? '' : 'bad']);
  if (a.kexp) out.push(['K-exp bound', `M0 = ${num(a.kexp.M0)}, C3 = ${num(a.kexp.C3, ' /s')}`]);
  if (s && s.theta_limit !== undefined) out.push(['θ-limit of T0', num(s.theta_limit, ' s')]);
  if (s && s.empirical_limit !== undefined) out.push(['empirical T0 limit', num(s.empirical_limit, ' s')]);
  return out;
}

/** Renders every run's card into `element`. */
export function renderSummaries(element, runs) {
  element.textContent = '';
  for (const run of runs) {
    const s = run.meta.summary;
    const card = el('section', { class: 'card', 'data-run': run.id, style: `border-left-color:${run.colour}` });
    card.append(el('h3', {}, el('span', { class: 'swatch', style: `background:${run.colour}` }), `${run.label}`,
      el('small', {}, ` ${run.kind}`)));
    const table = el('table');
    if (s) {
      const pairs = [
        ['law', `${s.law}, kv = ${num(s.kv)}, kω = ${num(s.komega)}, T0 = ${num(s.period_s, ' s')}`],
        ['robots', `${s.num_robots}, t_final = ${num(s.t_final_s, ' s')}`],
        ['final error E', num(s.final_max_error)],
        ['peak error', num(s.peak_max_error)],
        [`settling time (E < ${num(s.settling_threshold)})`, s.settling_time_s === null ? 'never' : num(s.settling_time_s, ' s')],
        ['decay rate', num(s.decay_rate_per_s, ' /s')],
        ['diverged', s.diverged ? `yes: ${s.diverged_reason ?? ''}` : 'no', s.diverged ? 'bad' : ''],
      ];
      if (s.network?.total) {
        const t = s.network.total;
        pairs.push(['network', `${t.sent} sent, ${t.delivered} delivered, ${t.lost} lost; age mean ${num(t.mean_age_s, ' s')}, max ${num(t.max_age_s, ' s')}`]);
        if (s.network.imperfections?.length) pairs.push(['imperfections', s.network.imperfections.join(', ')]);
      }
      if (s.drive?.robots) {
        const saturated = s.drive.robots.filter((r) => r.saturated_fraction > 0).length;
        pairs.push(['drives', `${s.drive.robots.length} bases, ${saturated} saturated some time${s.drive.leader_demand ? '; the leader asks more than the wheels give' : ''}`,
          saturated ? 'warn' : '']);
      }
      if (s.bodies?.close_approaches) pairs.push(['close approaches', String(s.bodies.close_approaches.count), s.bodies.close_approaches.count ? 'warn' : '']);
      if (s.engine === 'fleet' && s.recorded) pairs.push(['recorded', `${s.recorded.length} robots, ${num(s.ns_per_robot_interval, ' ns')} per robot-interval`]);
      rows(table, pairs);
    } else if (run.kind === 'sweep' && run.table) {
      rows(table, [['rows', String(run.table.rows)], ['columns', run.table.header.join(', ')]]);
    } else {
      rows(table, [['summary', 'no summary.json']]);
    }
    if (run.meta.analysis) {
      table.append(el('tr', {}, el('th', { colspan: 2, class: 'sub' }, `certificates (${run.meta.analysis_file})`)));
      rows(table, certificates(run.meta.analysis));
    }
    card.append(table);
    for (const note of run.meta.notes ?? []) card.append(el('p', { class: 'note' }, note));
    if (run.kind === 'sweep' && run.table) card.append(sweepTable(run.table));
    element.append(card);
  }
}

function sweepTable(t) {
  const table = el('table', { class: 'sweep' });
  table.append(el('tr', {}, ...t.header.map((h) => el('th', {}, h))));
  for (let i = 0; i < Math.min(t.rows, 100); i++)
    table.append(el('tr', {}, ...t.header.map((h) => el('td', {}, num(t.col[h][i])))));
  if (t.rows > 100) table.append(el('tr', {}, el('td', { colspan: t.header.length }, `… ${t.rows - 100} more rows`)));
  return table;
}
