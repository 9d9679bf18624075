// teamtune replay viewer: plays the match record embedded in the page (#record-data,
// docs/FILE-FORMATS.md "Match record") on a canvas. Nothing is fetched; every name from
// the record is put into the page as text.
(function () {
  'use strict';

  const record = JSON.parse(document.getElementById('record-data').textContent);
  const source = JSON.parse(document.getElementById('record-source').textContent);

  // ---- the record's layout ----
  const n = record.players_per_team;
  const players = 2 * n;                       // left 1..n, then right 1..n
  const COL = { time: 0, game: 1, mode: 2, side: 3, scoreLeft: 4, scoreRight: 5, ballX: 6, ballY: 7, ballZ: 8, players: 9 };
  const decisionBase = COL.players + 2 * players;
  const frames = record.frames;
  const last = frames.length - 1;
  const times = Float64Array.from(frames, (f) => f[COL.time]);
  const field = record.field;
  const config = record.config || {};
  const halfSeconds = config.referee && Number.isFinite(config.referee.half_seconds) ? config.referee.half_seconds : 300;
  const border = Math.max(3, (field.goal_depth || 2) + 1.5);
  const teamNames = [String(record.teams.left), String(record.teams.right)];
  const TEAM_COLOURS = ['#1c7ed6', '#e03131'];
  const GOALIE_COLOURS = ['#0b4a8f', '#8f1313'];

  function modeName(f) {
    const name = record.modes[f[COL.mode]];
    return name === undefined ? 'mode ' + f[COL.mode] : String(name).replace(/_/g, ' ');
  }
  function situationName(code) {
    if (code < 0) return '–';
    const name = record.situations[code];
    return name === undefined ? 'situation ' + code : String(name);
  }
  function actionName(code) {
    if (code < 0) return '–';
    const name = record.team_actions[String(code)];
    return name === undefined ? 'action ' + code : String(name);
  }
  function situationOf(f, p) { return f[decisionBase + 2 * p]; }
  function actionOf(f, p) { return f[decisionBase + 2 * p + 1]; }
  function teamOf(p) { return p < n ? 0 : 1; }
  function unumOf(p) { return (p % n) + 1; }

  // ---- team agreement per frame: all field players with a decision layer hold one team action ----
  // 2 agree, 1 disagree, 0 no decision layer
  const agreement = [new Uint8Array(frames.length), new Uint8Array(frames.length)];
  const agreementShare = [null, null];
  for (let team = 0; team < 2; ++team) {
    let decided = 0;
    let agreed = 0;
    for (let i = 0; i < frames.length; ++i) {
      let action = null;
      let state = 0;
      for (let u = 2; u <= n; ++u) {
        const a = actionOf(frames[i], team * n + u - 1);
        if (a < 0) continue;
        if (action === null) { action = a; state = 2; } else if (a !== action) { state = 1; }
      }
      agreement[team][i] = state;
      if (state > 0) { ++decided; if (state === 2) ++agreed; }
    }
    agreementShare[team] = decided ? agreed / decided : null;
  }
  // goals: frames where a score goes up
  const goals = [];
  for (let i = 1; i < frames.length; ++i) {
    if (frames[i][COL.scoreLeft] > frames[i - 1][COL.scoreLeft]) goals.push({ frame: i, team: 0 });
    if (frames[i][COL.scoreRight] > frames[i - 1][COL.scoreRight]) goals.push({ frame: i, team: 1 });
  }

  // ---- page elements ----
  const $ = (id) => document.getElementById(id);
  const pitch = $('pitch');
  const timeline = $('timeline');
  const tooltip = $('tooltip');
  const scrub = $('scrub');
  const playButton = $('play');
  const speed = $('speed');
  $('team-left').textContent = teamNames[0];
  $('team-right').textContent = teamNames[1];
  document.querySelector('.team.left .swatch').style.background = TEAM_COLOURS[0];
  document.querySelector('.team.right .swatch').style.background = TEAM_COLOURS[1];
  scrub.max = String(last);
  const result = record.result || {};
  const footerParts = [source, 'seed ' + record.seed, frames.length + ' frames'];
  if (result.hash) footerParts.push('state hash ' + result.hash);
  $('footer').textContent = footerParts.join(' · ');
  const legendParts = ['Players (with uniform numbers) and ball are drawn enlarged; a ball in the air is raised by its height above its shadow.',
    'Timeline: green = all field players of the team hold the same team action, orange = they differ, grey = no decision layer; white ticks mark goals.'];
  [0, 1].forEach((t) => {
    if (agreementShare[t] !== null) legendParts.push(teamNames[t] + ' agrees at ' + Math.round(100 * agreementShare[t]) + ' % of the frames.');
  });
  $('legend').textContent = legendParts.join(' ');

  // the side panel: one row per player, filled in every frame
  const tbody = document.querySelector('#players tbody');
  const rows = [];
  for (let team = 0; team < 2; ++team) {
    const head = document.createElement('tr');
    head.className = 'team-head';
    const cell = document.createElement('th');
    cell.colSpan = 3;
    const dot = document.createElement('span');
    dot.className = 'dot';
    dot.style.background = TEAM_COLOURS[team];
    cell.appendChild(dot);
    cell.appendChild(document.createTextNode(teamNames[team] + (team === 0 ? ' (left)' : ' (right)')));
    head.appendChild(cell);
    tbody.appendChild(head);
    for (let u = 1; u <= n; ++u) {
      const p = team * n + u - 1;
      const row = document.createElement('tr');
      row.dataset.player = String(p);
      const number = document.createElement('td');
      number.textContent = String(u) + (u === 1 ? ' (g)' : '');
      const situation = document.createElement('td');
      const action = document.createElement('td');
      row.append(number, situation, action);
      row.addEventListener('mouseenter', () => { hovered = p; draw(); });
      row.addEventListener('mouseleave', () => { hovered = -1; draw(); });
      row.addEventListener('click', () => { selected = selected === p ? -1 : p; draw(); });
      tbody.appendChild(row);
      rows.push({ row: row, situation: situation, action: action });
    }
  }

  // ---- playback state ----
  let time = times[0];       // ms of record time
  let playing = false;
  let lastTick = 0;
  let hovered = -1;
  let selected = -1;

  function frameAt(t) {
    let lo = 0;
    let hi = last;
    while (lo < hi) {
      const mid = (lo + hi + 1) >> 1;
      if (times[mid] <= t) lo = mid; else hi = mid - 1;
    }
    return lo;
  }
  function fraction(i, t) {
    if (i >= last) return 0;
    const span = times[i + 1] - times[i];
    return span > 0 ? Math.min(1, Math.max(0, (t - times[i]) / span)) : 0;
  }

  // ---- geometry ----
  let scale = 1;
  let ratio = 1;
  function layout() {
    ratio = window.devicePixelRatio || 1;
    const width = pitch.parentElement.clientWidth;
    const worldWidth = field.length + 2 * border;
    const worldHeight = field.width + 2 * border;
    scale = width / worldWidth;
    const height = Math.round(worldHeight * scale);
    pitch.style.width = width + 'px';
    pitch.style.height = height + 'px';
    pitch.width = Math.round(width * ratio);
    pitch.height = Math.round(height * ratio);
    timeline.style.width = width + 'px';
    timeline.style.height = '44px';
    timeline.width = Math.round(width * ratio);
    timeline.height = Math.round(44 * ratio);
    drawTimelineBase();
    draw();
  }
  function sx(x) { return (x + field.length / 2 + border) * scale; }
  function sy(y) { return (field.width / 2 + border - y) * scale; }

  function drawPitch(ctx) {
    const L = field.length;
    const W = field.width;
    ctx.fillStyle = '#2f7d32';
    ctx.fillRect(0, 0, pitch.width / ratio, pitch.height / ratio);
    // mowing stripes
    const stripes = 14;
    for (let k = 0; k < stripes; ++k) {
      if (k % 2) continue;
      ctx.fillStyle = '#348a37';
      ctx.fillRect(sx(-L / 2 + k * L / stripes), sy(W / 2), L / stripes * scale, W * scale);
    }
    ctx.strokeStyle = 'rgba(255,255,255,0.9)';
    ctx.lineWidth = Math.max(1.2, 0.12 * scale);
    ctx.strokeRect(sx(-L / 2), sy(W / 2), L * scale, W * scale);
    ctx.beginPath();
    ctx.moveTo(sx(0), sy(W / 2));
    ctx.lineTo(sx(0), sy(-W / 2));
    ctx.stroke();
    ctx.beginPath();
    ctx.arc(sx(0), sy(0), 9.15 * scale, 0, 2 * Math.PI);
    ctx.stroke();
    ctx.fillStyle = 'rgba(255,255,255,0.9)';
    ctx.beginPath();
    ctx.arc(sx(0), sy(0), Math.max(1.5, 0.2 * scale), 0, 2 * Math.PI);
    ctx.fill();
    const depth = field.penalty_area_depth || 16.5;
    const areaWidth = field.penalty_area_width || 40.32;
    const goalWidth = field.goal_width;
    const goalDepth = field.goal_depth || 2;
    for (const side of [-1, 1]) {
      const line = side * L / 2;
      ctx.strokeRect(Math.min(sx(line), sx(line - side * depth)), sy(areaWidth / 2), depth * scale, areaWidth * scale);
      const small = 5.5;
      const smallWidth = goalWidth + 11;
      ctx.strokeRect(Math.min(sx(line), sx(line - side * small)), sy(smallWidth / 2), small * scale, smallWidth * scale);
      // the goal behind the line
      ctx.fillStyle = 'rgba(255,255,255,0.22)';
      const gx = Math.min(sx(line), sx(line + side * goalDepth));
      ctx.fillRect(gx, sy(goalWidth / 2), goalDepth * scale, goalWidth * scale);
      ctx.strokeRect(gx, sy(goalWidth / 2), goalDepth * scale, goalWidth * scale);
    }
  }

  function playerPosition(f, g, t, p) {
    const x0 = f[COL.players + 2 * p];
    const y0 = f[COL.players + 2 * p + 1];
    const x1 = g[COL.players + 2 * p];
    const y1 = g[COL.players + 2 * p + 1];
    return { x: (x0 + (x1 - x0) * t) / 1000, y: (y0 + (y1 - y0) * t) / 1000 };
  }

  function playerRadius() { return Math.max(7, Math.min(11, 0.9 * scale)); }

  let positions = [];
  function draw() {
    const ctx = pitch.getContext('2d');
    ctx.setTransform(ratio, 0, 0, ratio, 0, 0);
    drawPitch(ctx);
    const i = frameAt(time);
    const f = frames[i];
    const g = frames[Math.min(last, i + 1)];
    const t = fraction(i, time);
    const r = playerRadius();
    positions = [];
    for (let p = 0; p < players; ++p) {
      const at = playerPosition(f, g, t, p);
      positions.push({ x: sx(at.x), y: sy(at.y) });
    }
    // the highlighted player's team action: the teammates that hold the same one
    const focus = hovered >= 0 ? hovered : selected;
    for (let p = 0; p < players; ++p) {
      const team = teamOf(p);
      const u = unumOf(p);
      const { x, y } = positions[p];
      ctx.beginPath();
      ctx.arc(x + 1, y + 1.5, r, 0, 2 * Math.PI);
      ctx.fillStyle = 'rgba(0,0,0,0.25)';
      ctx.fill();
      ctx.beginPath();
      ctx.arc(x, y, r, 0, 2 * Math.PI);
      ctx.fillStyle = u === 1 ? GOALIE_COLOURS[team] : TEAM_COLOURS[team];
      ctx.fill();
      ctx.lineWidth = 1.5;
      ctx.strokeStyle = '#ffffff';
      ctx.stroke();
      if (focus >= 0 && teamOf(focus) === team && u > 1 && actionOf(f, p) >= 0 && actionOf(f, p) === actionOf(f, focus) && p !== focus) {
        ctx.beginPath();
        ctx.arc(x, y, r + 3, 0, 2 * Math.PI);
        ctx.strokeStyle = 'rgba(255,236,153,0.9)';
        ctx.lineWidth = 2;
        ctx.stroke();
      }
      if (p === focus) {
        ctx.beginPath();
        ctx.arc(x, y, r + 4, 0, 2 * Math.PI);
        ctx.strokeStyle = '#ffe066';
        ctx.lineWidth = 3;
        ctx.stroke();
      }
      ctx.fillStyle = '#ffffff';
      ctx.font = '600 ' + Math.round(r * 1.05) + 'px system-ui, -apple-system, "Segoe UI", Roboto, Arial, sans-serif';
      ctx.textAlign = 'center';
      ctx.textBaseline = 'middle';
      ctx.fillText(String(u), x, y + 0.5);
    }
    // the ball: its shadow on the ground, the ball raised by its height
    const bx = (f[COL.ballX] + (g[COL.ballX] - f[COL.ballX]) * t) / 1000;
    const by = (f[COL.ballY] + (g[COL.ballY] - f[COL.ballY]) * t) / 1000;
    const bz = (f[COL.ballZ] + (g[COL.ballZ] - f[COL.ballZ]) * t) / 1000;
    const ballRadius = field.ball_radius || 0.111;
    const lift = Math.max(0, bz - ballRadius) * scale;
    const size = Math.max(4, 0.35 * scale) * (1 + Math.min(0.8, Math.max(0, bz - ballRadius) / 6));
    ctx.beginPath();
    ctx.ellipse(sx(bx), sy(by), Math.max(3, 0.3 * scale), Math.max(2, 0.18 * scale), 0, 0, 2 * Math.PI);
    ctx.fillStyle = 'rgba(0,0,0,0.35)';
    ctx.fill();
    ctx.beginPath();
    ctx.arc(sx(bx), sy(by) - lift, size, 0, 2 * Math.PI);
    ctx.fillStyle = '#ffffff';
    ctx.fill();
    ctx.lineWidth = 1.5;
    ctx.strokeStyle = '#212529';
    ctx.stroke();
    if (bz - ballRadius > 0.25) {
      ctx.font = '600 12px system-ui, -apple-system, "Segoe UI", Roboto, Arial, sans-serif';
      ctx.textAlign = 'left';
      ctx.fillStyle = '#fff3bf';
      ctx.fillText(bz.toFixed(1) + ' m', sx(bx) + size + 4, sy(by) - lift);
    }
    updateText(i, f, g, t, { x: bx, y: by, z: bz });
    drawTimelineCursor(i);
  }

  function clock(gameMs) {
    const seconds = gameMs / 1000;
    const half = seconds < halfSeconds ? '1st half' : '2nd half';
    const minutes = Math.floor(seconds / 60);
    const rest = seconds - 60 * minutes;
    return { half: half, text: String(minutes).padStart(2, '0') + ':' + rest.toFixed(1).padStart(4, '0') };
  }

  function updateText(i, f, g, t, ball) {
    $('score').textContent = f[COL.scoreLeft] + ' : ' + f[COL.scoreRight];
    const game = f[COL.game] + (g[COL.game] - f[COL.game]) * t;
    const c = clock(game);
    const mode = record.modes[f[COL.mode]];
    $('half').textContent = mode === 'game_over' ? 'full time' : c.half;
    $('clock').textContent = c.text;
    const restart = mode !== 'play_on' && mode !== 'game_over' && mode !== 'before_kick_off';
    $('mode').textContent = modeName(f) + (restart ? ' · ' + teamNames[f[COL.side]] : '');
    $('mode').dataset.mode = String(mode);
    $('frame-info').textContent = 'frame ' + (i + 1) + ' / ' + frames.length + ' · ' + (times[i] / 1000).toFixed(1) + ' s';
    if (String(i) !== scrub.value && document.activeElement !== scrub) scrub.value = String(i);
    $('ball-info').textContent = 'ball  x ' + ball.x.toFixed(1) + ' m,  y ' + ball.y.toFixed(1) + ' m,  height ' + ball.z.toFixed(2) + ' m';
    const focus = hovered >= 0 ? hovered : selected;
    for (let p = 0; p < players; ++p) {
      const entry = rows[p];
      entry.situation.textContent = situationName(situationOf(f, p));
      entry.action.textContent = actionName(actionOf(f, p));
      entry.row.classList.toggle('focus', p === focus);
    }
    if (hovered >= 0) showTooltip(hovered, f);
  }

  // ---- the agreement timeline ----
  // the agreement rows and goal ticks are drawn once into an offscreen canvas; each frame
  // copies it and adds the cursor (no pixel readback)
  const timelineBase = document.createElement('canvas');
  let cursorFrame = -1;
  function drawTimelineBase() {
    timelineBase.width = timeline.width;
    timelineBase.height = timeline.height;
    const ctx = timelineBase.getContext('2d');
    const width = timeline.width;
    const rowHeight = Math.floor(timeline.height / 2) - Math.round(2 * ratio);
    const COLOURS = ['#dee2e6', '#ffc078', '#37b24d'];
    ctx.clearRect(0, 0, width, timeline.height);
    for (let team = 0; team < 2; ++team) {
      const top = team * (rowHeight + Math.round(4 * ratio));
      for (let x = 0; x < width; ++x) {
        const from = Math.floor(x * frames.length / width);
        const to = Math.max(from + 1, Math.floor((x + 1) * frames.length / width));
        let agreed = 0;
        let differed = 0;
        for (let k = from; k < to && k < frames.length; ++k) {
          if (agreement[team][k] === 2) ++agreed; else if (agreement[team][k] === 1) ++differed;
        }
        ctx.fillStyle = agreed + differed === 0 ? COLOURS[0] : agreed >= differed ? COLOURS[2] : COLOURS[1];
        ctx.fillRect(x, top, 1, rowHeight);
      }
    }
    ctx.fillStyle = '#ffffff';
    for (const goal of goals) {
      const x = Math.round(goal.frame / frames.length * width);
      ctx.fillRect(x - ratio, 0, 2 * ratio, timeline.height);
    }
    cursorFrame = -1;
  }
  function drawTimelineCursor(i) {
    if (i === cursorFrame) return;
    cursorFrame = i;
    const ctx = timeline.getContext('2d');
    ctx.clearRect(0, 0, timeline.width, timeline.height);
    ctx.drawImage(timelineBase, 0, 0);
    const x = Math.round(i / Math.max(1, last) * (timeline.width - 2 * ratio)) + ratio;
    ctx.fillStyle = '#212529';
    ctx.fillRect(x - ratio, 0, 2 * ratio, timeline.height);
  }
  function seekFromTimeline(event) {
    const box = timeline.getBoundingClientRect();
    const share = Math.min(1, Math.max(0, (event.clientX - box.left) / box.width));
    seek(Math.round(share * last));
  }
  let dragging = false;
  timeline.addEventListener('pointerdown', (e) => { dragging = true; timeline.setPointerCapture(e.pointerId); seekFromTimeline(e); });
  timeline.addEventListener('pointermove', (e) => { if (dragging) seekFromTimeline(e); });
  timeline.addEventListener('pointerup', () => { dragging = false; });

  // ---- hover and selection on the pitch ----
  function nearestPlayer(event) {
    const box = pitch.getBoundingClientRect();
    const x = event.clientX - box.left;
    const y = event.clientY - box.top;
    let best = -1;
    let bestDistance = (playerRadius() + 4) * (playerRadius() + 4);
    positions.forEach((at, p) => {
      const d = (at.x - x) * (at.x - x) + (at.y - y) * (at.y - y);
      if (d <= bestDistance) { best = p; bestDistance = d; }
    });
    return best;
  }
  function showTooltip(p, f) {
    const at = positions[p];
    tooltip.hidden = false;
    tooltip.replaceChildren();
    const title = document.createElement('strong');
    title.textContent = teamNames[teamOf(p)] + ' #' + unumOf(p) + (unumOf(p) === 1 ? ' (goalie)' : '');
    const situation = document.createElement('div');
    situation.textContent = 'situation: ' + situationName(situationOf(f, p));
    const action = document.createElement('div');
    action.textContent = 'team action: ' + actionName(actionOf(f, p));
    tooltip.append(title, situation, action);
    const left = Math.min(at.x + 14, pitch.clientWidth - tooltip.offsetWidth - 4);
    tooltip.style.left = Math.max(0, left) + 'px';
    tooltip.style.top = Math.max(0, at.y - tooltip.offsetHeight - 10) + 'px';
  }
  pitch.addEventListener('mousemove', (e) => {
    const p = nearestPlayer(e);
    if (p !== hovered) {
      hovered = p;
      if (p < 0) tooltip.hidden = true;
      draw();
    }
  });
  pitch.addEventListener('mouseleave', () => { hovered = -1; tooltip.hidden = true; draw(); });
  pitch.addEventListener('click', (e) => { const p = nearestPlayer(e); selected = p === selected ? -1 : p; draw(); });

  // ---- controls ----
  function setPlaying(on) {
    playing = on;
    playButton.textContent = on ? '❚❚ pause' : '▶ play';
    playButton.setAttribute('aria-pressed', on ? 'true' : 'false');
    if (on) {
      if (frameAt(time) >= last) time = times[0];
      lastTick = performance.now();
      requestAnimationFrame(tick);
    }
  }
  function tick(now) {
    if (!playing) return;
    const elapsed = Math.min(250, Math.max(0, now - lastTick));
    lastTick = now;
    time = Math.min(times[last], time + elapsed * Number(speed.value));
    draw();
    if (time >= times[last]) { setPlaying(false); return; }
    requestAnimationFrame(tick);
  }
  function seek(i) {
    const index = Math.max(0, Math.min(last, Math.round(i)));
    time = times[index];
    scrub.value = String(index);
    draw();
  }
  playButton.addEventListener('click', () => setPlaying(!playing));
  scrub.addEventListener('input', () => seek(Number(scrub.value)));
  document.addEventListener('keydown', (e) => {
    if (e.target === speed) return;
    if (e.key === ' ' && e.target !== playButton) { e.preventDefault(); setPlaying(!playing); }
    if (e.target === scrub) return;
    if (e.key === 'ArrowRight') { setPlaying(false); seek(frameAt(time) + 1); }
    if (e.key === 'ArrowLeft') { setPlaying(false); seek(frameAt(time) - 1); }
  });
  window.addEventListener('resize', layout);

  window.teamtuneReplay = {
    frameCount: frames.length,
    frame: () => frameAt(time),
    playing: () => playing,
    play: () => setPlaying(true),
    pause: () => setPlaying(false),
    seek: seek,
    agreementShare: agreementShare,
    // where player p (left 1..n, then right 1..n, from 0) is drawn, in page pixels
    playerOnPage: (p) => {
      const box = pitch.getBoundingClientRect();
      return { x: box.left + window.scrollX + positions[p].x, y: box.top + window.scrollY + positions[p].y };
    },
  };
  layout();
  document.documentElement.dataset.ready = 'yes';
})();
