// The page of `cotrack view`: loads the served runs (data/), draws them (draw/) and ties
// the controls to the time cursor. window.cotrackView is its handle for tests and the
// bench: what was drawn, the cursor, play/pause, frame counts.
//
// Live mode (`?live=ws://HOST:PORT`, the URL `cotrack view --live` prints): the one run is
// filled by a Foxglove WebSocket client (data/live_source.js) as the fleet runs; the cursor
// follows the newest sample until the slider is moved back, and again once it is moved to
// the end.

import 'uplot/dist/uPlot.min.css';
import './style.css';
import { LiveSource } from './data/live_source.js';
import { loadServedRuns, PALETTE } from './data/run_loader.js';
import { FormationView } from './draw/formation.js';
import { ErrorPlot } from './draw/plots.js';
import { renderSummaries } from './draw/summary.js';
import { Player } from './player.js';

const $ = (id) => document.getElementById(id);

function formatTime(t) {
  return `${t.toFixed(t < 100 ? 3 : 2)} s`;
}

async function start() {
  const status = $('status');
  const liveUrl = new URLSearchParams(location.search).get('live');
  let runs = [];
  if (!liveUrl) {
    try {
      runs = await loadServedRuns();
    } catch (e) {
      status.textContent = `cannot load the runs: ${e.message}`;
      status.className = 'error';
      throw e;
    }
  }
  const visible = new Set(runs.map((r) => r.id));
  const shown = () => runs.filter((r) => visible.has(r.id));

  const formation = new FormationView($('formation'));
  const plot = new ErrorPlot($('errors'), { onPick: (t) => player.setTime(t) });
  const slider = $('slider');
  const label = $('time');
  const player = new Player({
    onTime: (t) => {
      formation.draw(shown(), t);
      plot.setTime(t);
      slider.value = String(t);
      label.textContent = formatTime(t);
    },
  });
  player.onState = () => ($('play').textContent = player.playing ? '❚❚ pause' : '▶ play');
  formation.onchange = () => formation.draw(shown(), player.t);

  const refresh = () => {
    player.setRuns(shown());
    slider.min = String(player.t0);
    slider.max = String(player.t1);
    slider.step = 'any';
    plot.setRuns(shown());
    renderSummaries($('summaries'), runs);
    player.setTime(player.t);
  };

  // The run list: colour, label, kind, a box to hide it.
  const list = $('runs');
  const addToList = (r) => {
    const box = document.createElement('input');
    box.type = 'checkbox';
    box.checked = true;
    box.addEventListener('change', () => {
      box.checked ? visible.add(r.id) : visible.delete(r.id);
      refresh();
    });
    const item = document.createElement('label');
    item.className = 'run';
    item.dataset.run = r.id;
    const swatch = document.createElement('span');
    swatch.className = 'swatch';
    swatch.style.background = r.colour;
    item.append(box, swatch, `${r.label} `);
    const kind = document.createElement('small');
    kind.textContent = r.kind + (r.n ? `, ${r.n > 0 && r.leaderSlot >= 0 ? r.n - 1 : r.n} robots` : '');
    item.append(kind);
    list.append(item);
  };
  runs.forEach(addToList);

  let follow = true; // live: the cursor on the newest sample
  slider.addEventListener('input', () => {
    follow = Number(slider.value) >= player.t1;
    player.setTime(Number(slider.value));
  });
  $('play').addEventListener('click', () => player.toggle());
  $('back').addEventListener('click', () => player.step(-1));
  $('forward').addEventListener('click', () => player.step(+1));
  $('speed').addEventListener('change', (e) => (player.speed = Number(e.target.value)));
  $('fit').addEventListener('click', () => {
    formation.fit(shown());
    formation.draw(shown(), player.t);
  });
  for (const key of ['trails', 'edges', 'polygon', 'leaderPath'])
    $(`show-${key}`).addEventListener('change', (e) => {
      formation.show[key] = e.target.checked;
      formation.draw(shown(), player.t);
    });
  document.addEventListener('keydown', (e) => {
    if (e.target instanceof HTMLInputElement && e.target.type !== 'range' && e.target.type !== 'checkbox') return;
    if (e.key === ' ') player.toggle(), e.preventDefault();
    else if (e.key === 'ArrowRight') player.step(+1), e.preventDefault();
    else if (e.key === 'ArrowLeft') player.step(-1), e.preventDefault();
  });
  window.addEventListener('resize', () => {
    plot.resize();
    formation.draw(shown(), player.t);
  });

  formation.fit(shown());
  refresh();
  status.textContent = `${runs.length} run${runs.length === 1 ? '' : 's'}`;

  let live = null;
  if (liveUrl) {
    // Redrawn once per animation frame at most, the curves every half second.
    let scheduled = false, lastPlot = 0;
    const liveRefresh = () => {
      scheduled = false;
      const r = shown();
      player.setRuns(r);
      slider.min = String(player.t0);
      slider.max = String(player.t1);
      // The curves, and the frame around every path so far, twice a second.
      const now = performance.now();
      if (now - lastPlot > 500) plot.setRuns(r), formation.fit(r), (lastPlot = now);
      player.setTime(follow ? player.t1 : player.t);
      const s = live.stats();
      const e = s.lastErrors;
      status.textContent = `live: ${s.samples} samples` + (e ? `, E = ${e.E.toPrecision(3)} at t = ${e.t.toFixed(2)} s` : '') +
        `, ${s.events} alarm${s.events === 1 ? '' : 's'}`;
      renderLiveEvents($('summaries'), live);
    };
    live = new LiveSource(liveUrl, {
      colour: PALETTE[0],
      onStatus: (s) => (status.textContent = s),
      onModel: (m) => {
        runs = [m];
        visible.add(m.id);
        addToList(m);
      },
      onSample: () => {
        if (!scheduled) (scheduled = true), requestAnimationFrame(liveRefresh);
      },
    });
    live.connect();
  }

  window.cotrackView = {
    runs: () => runs.map((r) => ({ id: r.id, label: r.label, kind: r.kind, colour: r.colour, robots: Array.from(r.robotIds),
      samples: r.count, t0: r.count ? r.times[0] : null, t1: r.count ? r.times[r.count - 1] : null, visible: visible.has(r.id) })),
    drawn: () => formation.drawn(),
    drawnSamples: () => formation.drawnSamples(),
    time: () => player.t,
    setTime: (t) => player.setTime(t),
    step: (dir) => player.step(dir),
    play: () => player.play(),
    pause: () => player.pause(),
    playing: () => player.playing,
    setSpeed: (s) => (player.speed = s, $('speed').value = String(s)),
    setVisible: (id, on) => {
      on ? visible.add(id) : visible.delete(id);
      refresh();
    },
    plotSeries: () => plot.seriesCount,
    frameStats: () => ({ frames: player.frames, drawMs: player.drawMs }),
    resetFrameStats: () => ((player.frames = 0), (player.drawMs = 0)),
    live: () => (live ? live.stats() : null),
  };
  document.body.dataset.ready = 'true';
}

/** Live mode's summary: the monitor's newest E(t_k) and its alarms, newest first. */
function renderLiveEvents(element, live) {
  const s = live.stats();
  element.textContent = '';
  const card = document.createElement('section');
  card.className = 'card';
  const h = document.createElement('h3');
  h.textContent = `monitor (${s.server ?? 'live'})`;
  card.append(h);
  const p = document.createElement('p');
  const e = s.lastErrors;
  p.textContent = e ? `t = ${e.t.toFixed(3)} s: E = ${e.E.toPrecision(4)}; ${s.events} alarm(s)` : 'no sample yet';
  card.append(p);
  const list = document.createElement('ul');
  for (const ev of [...s.recentEvents].reverse()) {
    const li = document.createElement('li');
    li.textContent = `t = ${ev.t_s.toFixed(3)} s: ${ev.rule} ${ev.robot === 0 ? 'leader' : `robot ${ev.robot}`}: ` +
      `${Number(ev.value).toPrecision(3)} > ${Number(ev.limit).toPrecision(3)}`;
    list.append(li);
  }
  card.append(list);
  element.append(card);
}

window.cotrackViewReady = start();
