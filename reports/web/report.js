// teamtune report: draws the charts of the page with Vega-Lite from the JSON data island
// (#report-data) that `teamtune report` wrote. Text and tables are already in the page;
// everything here only reads the data island and never touches the network.
(function () {
  'use strict';

  const scriptMs = performance.now();
  // `let`: a served page's live script hands in newer data (state.redraw)
  let data = JSON.parse(document.getElementById('report-data').textContent);
  // renderMs: from navigation start until every chart is drawn; scriptMs: when this script began
  const state = { data: data, specs: {}, views: {}, timings: {}, errors: [], scriptMs: scriptMs, renderMs: null, ready: null };
  window.teamtuneReport = state;

  const COLOURS = {
    trial: '#4c78a8',
    best: '#e8590c',
    failed: '#c92a2a',
    training: '#4c78a8',
    heldOut: '#e8590c',
    positive: '#2166ac',
    negative: '#b2182b',
    absent: '#e9ecef',
  };
  const FONT = 'system-ui, -apple-system, "Segoe UI", Roboto, "Helvetica Neue", Arial, sans-serif';
  const CONFIG = {
    font: FONT,
    background: null,
    view: { stroke: null },
    axis: {
      labelColor: '#3e4c59', titleColor: '#1f2933', gridColor: '#edf0f3', domainColor: '#9aa5b1',
      tickColor: '#9aa5b1', labelFontSize: 11, titleFontSize: 12, titleFontWeight: 600, labelLimit: 220,
    },
    legend: { labelFontSize: 12, titleFontSize: 12, labelColor: '#3e4c59', titleColor: '#1f2933', labelLimit: 260 },
    title: { fontSize: 13, fontWeight: 600, anchor: 'start', color: '#1f2933', offset: 8 },
    concat: { spacing: 28 },
  };
  // above this many trials the convergence chart is drawn on a canvas (thousands of SVG nodes are slow), without per-trial error bars
  const MANY_TRIALS = data.many_trials;
  // trial numbers are whole
  const TRIAL_AXIS = { tickMinStep: 1, format: 'd' };

  function valid(x) { return x !== null && x !== undefined && Number.isFinite(x); }
  function minus(a, b) { return valid(a) && valid(b) ? a - b : null; }
  function plus(a, b) { return valid(a) && valid(b) ? a + b : null; }

  // ---- convergence of one run ----
  // Three row sets from the run's columns: the trials with an objective, the failed ones,
  // and the best-so-far curve as its steps (the trials that took the lead, and the last
  // trial, where the step line ends). A step line through those points is the same line
  // as through every trial, with far fewer points to draw for a long run.
  function convergenceRows(run) {
    const c = run.convergence;
    const ok = [];
    const failed = [];
    const steps = [];
    for (let i = 0; i < c.number.length; ++i) {
      const objective = c.objective[i];
      const se = c.standard_error[i];
      if (valid(objective)) {
        ok.push({ number: c.number[i], objective: objective, standard_error: se, low: minus(objective, se), high: plus(objective, se) });
      } else {
        failed.push({ number: c.number[i] });
      }
      const best = c.best_objective[i];
      if (!valid(best)) continue;
      const leads = !steps.length || best !== steps[steps.length - 1].best_objective;
      if (leads || i === c.number.length - 1) {
        const bestSe = c.best_standard_error[i];
        steps.push({
          number: c.number[i], best_objective: best, best_standard_error: bestSe, best_number: c.best_number[i],
          best_low: valid(bestSe) ? best - bestSe : best, best_high: valid(bestSe) ? best + bestSe : best,
          improvement: leads,
        });
      }
    }
    return { ok: ok, failed: failed, steps: steps };
  }

  function convergenceSpec(run) {
    const rows = convergenceRows(run);
    const many = run.convergence.number.length > MANY_TRIALS;
    const numbers = run.convergence.number;
    const last = numbers.length ? numbers[numbers.length - 1] : 1;
    const yTitle = 'objective (' + (run.objective && run.objective.text ? run.objective.text : 'per match') + ')';
    const series = rows.failed.length
      ? { domain: ['trial objective ± SE', 'best so far ± SE', 'failed trial'], range: [COLOURS.trial, COLOURS.best, COLOURS.failed] }
      : { domain: ['trial objective ± SE', 'best so far ± SE'], range: [COLOURS.trial, COLOURS.best] };
    // a long run's thousands of error bars would only grey the chart: there each trial's SE is in its tooltip
    const errorBars = many ? [] : [{
      data: { name: 'ok' },
      mark: { type: 'rule', color: COLOURS.trial, opacity: 0.3, strokeWidth: 1 },
      encoding: { y: { field: 'low', type: 'quantitative', title: yTitle }, y2: { field: 'high' } },
    }];
    const layers = [
      {
        data: { name: 'steps' },
        mark: { type: 'area', interpolate: 'step-after', opacity: 0.16, color: COLOURS.best },
        encoding: { y: { field: 'best_low', type: 'quantitative', title: yTitle }, y2: { field: 'best_high' } },
      },
      ...errorBars,
      {
        data: { name: 'ok' },
        mark: { type: 'point', filled: true, size: many ? 9 : 26, opacity: many ? 0.55 : 0.8 },
        encoding: {
          y: { field: 'objective', type: 'quantitative', title: yTitle },
          color: { datum: 'trial objective ± SE', scale: series, legend: { title: null, orient: 'top', direction: 'horizontal' } },
          tooltip: [
            { field: 'number', title: 'trial' },
            { field: 'objective', format: '.4f' },
            { field: 'standard_error', title: 'SE', format: '.4f' },
          ],
        },
      },
      {
        data: { name: 'steps' },
        mark: { type: 'line', interpolate: 'step-after', strokeWidth: 2.5 },
        encoding: {
          y: { field: 'best_objective', type: 'quantitative', title: yTitle },
          color: { datum: 'best so far ± SE', scale: series },
        },
      },
      {
        data: { name: 'steps' },
        transform: [{ filter: 'datum.improvement' }],
        mark: { type: 'point', filled: true, size: 34, strokeWidth: 0 },
        encoding: {
          y: { field: 'best_objective', type: 'quantitative', title: yTitle },
          color: { datum: 'best so far ± SE', scale: series },
          tooltip: [
            { field: 'number', title: 'new best at trial' },
            { field: 'best_objective', title: 'best', format: '.4f' },
            { field: 'best_standard_error', title: 'SE', format: '.4f' },
          ],
        },
      },
    ];
    if (rows.failed.length) {
      layers.push({
        data: { name: 'failed' },
        mark: { type: 'point', shape: 'cross', size: 40, filled: true },
        encoding: {
          y: { value: 312 },
          color: { datum: 'failed trial', scale: series },
          tooltip: [{ field: 'number', title: 'failed trial' }],
        },
      });
    }
    return {
      renderer: many ? 'canvas' : 'svg',
      spec: {
        width: 'container', height: 320, config: CONFIG, autosize: { type: 'fit-x', contains: 'padding' },
        datasets: rows,
        encoding: { x: { field: 'number', type: 'quantitative', title: 'trial', scale: { domain: [1, Math.max(2, last)], nice: false }, axis: TRIAL_AXIS } },
        layer: layers,
      },
    };
  }

  // ---- weight heatmaps ----
  function cells(heatmap, values, tuned) {
    const rows = [];
    heatmap.situations.forEach((situation, s) => {
      heatmap.goals.forEach((goal, g) => {
        const value = values[s][g];
        rows.push({ situation: situation, goal: goal, value: valid(value) ? value : null, tuned: tuned(situation, goal) });
      });
    });
    return rows;
  }

  // whether the run tunes a weight, when it tunes only some (null: it tunes all, or says nothing)
  function tunedTest(run) {
    const situations = run.summary.tuned_situations;
    const goals = run.summary.tuned_goals;
    if (!Array.isArray(situations) || !Array.isArray(goals)) return null;
    const all = run.heatmap.situations.every((s) => situations.includes(s)) && run.heatmap.goals.every((g) => goals.includes(g));
    return all ? null : (situation, goal) => situations.includes(situation) && goals.includes(goal);
  }

  function matrixPanel(heatmap, title, rows, colour, showY, format) {
    return {
      title: title,
      width: heatmap.goals.length * 36,
      height: heatmap.situations.length * 24,
      data: { values: rows },
      encoding: {
        x: { field: 'goal', type: 'nominal', sort: heatmap.goals, title: null, axis: { labelAngle: -40, labelLimit: 180, ticks: false, domain: false } },
        y: { field: 'situation', type: 'nominal', sort: heatmap.situations, title: null, axis: showY ? { ticks: false, domain: false } : null },
      },
      layer: [
        { mark: { type: 'rect', color: COLOURS.absent, stroke: '#fff', strokeWidth: 1 } },
        {
          transform: [{ filter: 'isValid(datum.value)' }],
          mark: { type: 'rect', stroke: '#fff', strokeWidth: 1 },
          encoding: {
            color: colour,
            tooltip: [{ field: 'situation' }, { field: 'goal' }, { field: 'value', format: '.4f' }],
          },
        },
        {
          transform: [{ filter: 'isValid(datum.value)' }],
          mark: { type: 'text', fontSize: 9.5 },
          encoding: {
            text: { field: 'value', type: 'quantitative', format: format },
            color: { condition: { test: colour.darkTest, value: '#ffffff' }, value: '#1f2933' },
          },
        },
        {
          transform: [{ filter: 'datum.tuned' }],
          mark: { type: 'rect', fillOpacity: 0, stroke: '#1f2933', strokeWidth: 2 },
        },
      ],
    };
  }

  function heatmapSpec(run) {
    const h = run.heatmap;
    const tuned = tunedTest(run) || (() => false);
    const panels = [];
    let largest = 0;
    [h.best, h.default].forEach((m) => {
      if (!m) return;
      m.values.forEach((row) => row.forEach((v) => { if (valid(v)) largest = Math.max(largest, Math.abs(v)); }));
    });
    largest = largest > 0 ? largest : 1;
    const weightColour = {
      field: 'value', type: 'quantitative', title: 'weight',
      scale: { scheme: 'blues', domain: [0, largest] },
      legend: { orient: 'right', gradientLength: Math.max(120, h.situations.length * 24 - 20) },
      darkTest: 'datum.value > ' + (0.6 * largest),
    };
    if (h.best) panels.push(matrixPanel(h, 'best trial #' + h.best.number, cells(h, h.best.values, tuned), weightColour, true, '.2f'));
    if (h.default) panels.push(matrixPanel(h, 'default', cells(h, h.default.values, tuned), weightColour, !h.best, '.2f'));
    const top = { hconcat: panels, resolve: { scale: { color: 'shared' } } };
    if (!(h.best && h.default)) return { renderer: 'svg', spec: Object.assign({ config: CONFIG }, top) };
    let change = 0;
    const diff = cells(h, h.best.values, tuned).map((cell, i) => {
      const s = Math.floor(i / h.goals.length);
      const g = i % h.goals.length;
      const d = h.default.values[s][g];
      const value = valid(cell.value) && valid(d) ? cell.value - d : null;
      if (valid(value)) change = Math.max(change, Math.abs(value));
      return { situation: cell.situation, goal: cell.goal, value: value, tuned: cell.tuned };
    });
    change = change > 0 ? change : 1;
    const diffColour = {
      field: 'value', type: 'quantitative', title: 'best − default',
      scale: { scheme: 'redblue', domain: [-change, change] },
      legend: { orient: 'right', gradientLength: Math.max(120, h.situations.length * 24 - 20) },
      darkTest: 'abs(datum.value) > ' + (0.6 * change),
    };
    return {
      renderer: 'svg',
      spec: {
        config: CONFIG,
        vconcat: [top, matrixPanel(h, 'change: best − default', diff, diffColour, true, '+.2f')],
        resolve: { scale: { color: 'independent' }, legend: { color: 'independent' } },
      },
    };
  }

  // ---- parameter importance ----
  function importanceSpec(run) {
    const imp = run.importance;
    const h = run.heatmap;
    const params = imp.parameters.map((p) => ({
      situation: p.situation, goal: p.goal, rho: valid(p.rho) ? p.rho : null,
      label: p.situation + ' · ' + p.goal, min: p.min, max: p.max,
    }));
    const ranked = params.filter((p) => p.rho !== null).sort((a, b) => Math.abs(b.rho) - Math.abs(a.rho)).slice(0, 20);
    // the map's colours span the strongest correlation seen (at least the 5 % line), so weak ones stay visible
    const strongest = Math.min(1, Math.ceil(10 * Math.max(imp.threshold, ranked.length ? Math.abs(ranked[0].rho) : 0)) / 10);
    const barSpan = Math.max(0.5, strongest);
    const bars = {
      title: 'the ' + ranked.length + ' weights most associated with the objective',
      width: 380,
      height: Math.max(80, ranked.length * 17),
      layer: [
        {
          data: { values: ranked },
          mark: { type: 'bar', cornerRadiusEnd: 2, height: 12 },
          encoding: {
            y: { field: 'label', type: 'nominal', sort: ranked.map((p) => p.label), title: null, axis: { ticks: false, labelLimit: 260 } },
            x: { field: 'rho', type: 'quantitative', title: "Spearman's ρ with the objective", scale: { domain: [-barSpan, barSpan] } },
            color: { condition: { test: 'datum.rho >= 0', value: COLOURS.positive }, value: COLOURS.negative },
            tooltip: [
              { field: 'situation' }, { field: 'goal' }, { field: 'rho', title: 'ρ', format: '+.3f' },
              { field: 'min', title: 'lowest weight tried', format: '.3f' }, { field: 'max', title: 'highest weight tried', format: '.3f' },
            ],
          },
        },
        {
          data: { values: [{ x: -imp.threshold }, { x: 0 }, { x: imp.threshold }] },
          mark: { type: 'rule' },
          encoding: {
            x: { field: 'x', type: 'quantitative' },
            strokeDash: { condition: { test: 'datum.x === 0', value: [1, 0] }, value: [4, 3] },
            color: { condition: { test: 'datum.x === 0', value: '#52606d' }, value: '#9aa5b1' },
          },
        },
      ],
    };
    const grid = {
      title: 'ρ of every weight (grey: not varied)',
      width: h.goals.length * 30,
      height: h.situations.length * 22,
      data: { values: params },
      encoding: {
        x: { field: 'goal', type: 'nominal', sort: h.goals, title: null, axis: { labelAngle: -40, labelLimit: 180, ticks: false, domain: false } },
        y: { field: 'situation', type: 'nominal', sort: h.situations, title: null, axis: { ticks: false, domain: false } },
      },
      layer: [
        { mark: { type: 'rect', color: COLOURS.absent, stroke: '#fff', strokeWidth: 1 } },
        {
          transform: [{ filter: 'isValid(datum.rho)' }],
          mark: { type: 'rect', stroke: '#fff', strokeWidth: 1 },
          encoding: {
            color: { field: 'rho', type: 'quantitative', title: 'ρ', scale: { scheme: 'redblue', domain: [-strongest, strongest] }, legend: { orient: 'right' } },
            tooltip: [{ field: 'situation' }, { field: 'goal' }, { field: 'rho', title: 'ρ', format: '+.3f' }],
          },
        },
      ],
    };
    return { renderer: 'svg', spec: { config: CONFIG, hconcat: [bars, grid], resolve: { scale: { color: 'independent' } } } };
  }

  // ---- training vs held-out ----
  function validationSpec(run) {
    const rows = [];
    run.validations.forEach((v) => {
      const label = v.label + (valid(v.trial_number) ? ' (trial #' + v.trial_number + ')' : '');
      if (valid(v.training_objective)) {
        rows.push({ label: label, kind: 'training seeds', objective: v.training_objective, se: v.training_standard_error,
          low: valid(v.training_standard_error) ? v.training_objective - v.training_standard_error : v.training_objective,
          high: valid(v.training_standard_error) ? v.training_objective + v.training_standard_error : v.training_objective });
      }
      rows.push({ label: label, kind: 'held-out seeds', objective: v.objective, se: v.standard_error, matches: v.matches,
        low: valid(v.standard_error) ? v.objective - v.standard_error : v.objective,
        high: valid(v.standard_error) ? v.objective + v.standard_error : v.objective });
    });
    const colour = { field: 'kind', type: 'nominal', title: null,
      scale: { domain: ['training seeds', 'held-out seeds'], range: [COLOURS.training, COLOURS.heldOut] },
      legend: { orient: 'top', direction: 'horizontal' } };
    const labels = Array.from(new Set(rows.map((r) => r.label)));
    const y = { field: 'label', type: 'nominal', sort: labels, title: null, axis: { ticks: false } };
    const yOffset = { field: 'kind', sort: ['training seeds', 'held-out seeds'] };
    return {
      renderer: 'svg',
      spec: {
        config: CONFIG, width: 'container', height: Math.max(90, labels.length * 52), autosize: { type: 'fit-x', contains: 'padding' },
        data: { values: rows },
        layer: [
          { data: { values: [{ zero: 0 }] }, mark: { type: 'rule', color: '#9aa5b1', strokeDash: [4, 3] },
            encoding: { x: { field: 'zero', type: 'quantitative' } } },
          { mark: { type: 'rule', strokeWidth: 2 },
            encoding: { y: y, yOffset: yOffset, x: { field: 'low', type: 'quantitative', title: 'objective ± SE', scale: { zero: false } }, x2: { field: 'high' }, color: colour } },
          { mark: { type: 'point', filled: true, size: 80 },
            encoding: {
              y: y, yOffset: yOffset, x: { field: 'objective', type: 'quantitative' }, color: colour,
              tooltip: [{ field: 'label', title: 'weights' }, { field: 'kind', title: 'on' }, { field: 'objective', format: '.4f' }, { field: 'se', title: 'SE', format: '.4f' }],
            } },
        ],
      },
    };
  }

  // ---- match statistic distributions ----
  const METRICS = [
    { key: 'possession', title: 'possession', format: '.0%' },
    { key: 'passes_completed', title: 'passes completed', format: 'd' },
    { key: 'shots', title: 'shots', format: 'd' },
    { key: 'team_agreement', title: 'team agreement', format: '.0%' },
    { key: 'oracle_agreement', title: 'oracle agreement', format: '.0%' },
  ];

  // the q-quantile of sorted values, interpolated linearly between order statistics
  function quantile(sorted, q) {
    const at = (sorted.length - 1) * q;
    const below = Math.floor(at);
    const above = Math.min(sorted.length - 1, below + 1);
    return sorted[below] + (sorted[above] - sorted[below]) * (at - below);
  }

  // Box plots drawn from quartiles computed here (the whiskers span min to max), with one
  // faint tick per match: the same picture as Vega-Lite's boxplot at a fraction of its
  // compile time.
  function matchStatsSpec(run) {
    const rows = [];
    const groups = [];
    run.match_stats.forEach((group) => {
      if (!group.matches.length) return;
      const name = group.name + ' (' + group.matches.length + ')';
      groups.push(name);
      group.matches.forEach((m) => rows.push(Object.assign({ group: name }, m)));
    });
    // one legend for all the small charts: they share the colour scale
    const colour = { field: 'group', type: 'nominal', title: null, sort: groups, scale: { domain: groups, scheme: 'tableau10' },
      legend: { orient: 'bottom', direction: 'vertical', title: null } };
    const width = 370;
    const groupAxis = { field: 'group', type: 'nominal', sort: groups, title: null, axis: { ticks: false, labelLimit: 240 } };
    const charts = [{
      title: 'goal difference (share of matches)',
      width: width, height: 150,
      data: { values: rows },
      transform: [
        { aggregate: [{ op: 'count', as: 'n' }], groupby: ['group', 'goal_difference'] },
        { joinaggregate: [{ op: 'sum', field: 'n', as: 'total' }], groupby: ['group'] },
        { calculate: 'datum.n / datum.total', as: 'share' },
      ],
      mark: { type: 'bar', cornerRadiusTopLeft: 2, cornerRadiusTopRight: 2 },
      encoding: {
        x: { field: 'goal_difference', type: 'ordinal', title: 'goals for − against', axis: { labelAngle: 0 } },
        xOffset: { field: 'group', sort: groups },
        y: { field: 'share', type: 'quantitative', title: null, axis: { format: '.0%' } },
        color: colour,
        tooltip: [{ field: 'group' }, { field: 'goal_difference', title: 'goal difference' }, { field: 'n', title: 'matches' }, { field: 'share', format: '.0%' }],
      },
    }];
    METRICS.forEach((metric) => {
      const values = rows.filter((r) => valid(r[metric.key]));
      if (!values.length) return;
      const boxes = [];
      groups.forEach((group) => {
        const sorted = values.filter((r) => r.group === group).map((r) => r[metric.key]).sort((a, b) => a - b);
        if (!sorted.length) return;
        boxes.push({ group: group, n: sorted.length, min: sorted[0], q1: quantile(sorted, 0.25), median: quantile(sorted, 0.5),
          q3: quantile(sorted, 0.75), max: sorted[sorted.length - 1] });
      });
      const valueFormat = metric.format === 'd' ? '.2f' : '.3f';
      const x = { type: 'quantitative', title: null, scale: { zero: false }, axis: { format: metric.format, tickCount: 6 } };
      const summary = [{ field: 'group' }, { field: 'n', title: 'matches' }, { field: 'min', format: valueFormat },
        { field: 'q1', format: valueFormat }, { field: 'median', format: valueFormat }, { field: 'q3', format: valueFormat },
        { field: 'max', format: valueFormat }];
      charts.push({
        title: metric.title,
        width: width, height: Math.max(60, groups.length * 34),
        encoding: { y: groupAxis },
        layer: [
          { data: { values: boxes }, mark: { type: 'rule', color: '#52606d' },
            encoding: { x: Object.assign({ field: 'min' }, x), x2: { field: 'max' } } },
          { data: { values: boxes }, mark: { type: 'bar', size: 16, opacity: 0.85 },
            encoding: { x: Object.assign({ field: 'q1' }, x), x2: { field: 'q3' }, color: colour, tooltip: summary } },
          { data: { values: boxes }, mark: { type: 'tick', color: '#1f2933', thickness: 2, size: 16 },
            encoding: { x: Object.assign({ field: 'median' }, x), tooltip: summary } },
          { data: { values: values }, mark: { type: 'tick', color: '#1f2933', opacity: 0.25, thickness: 1, size: 22 },
            encoding: {
              x: Object.assign({ field: metric.key }, x),
              tooltip: [{ field: 'group' }, { field: 'seed' }, { field: 'opponent' }, { field: 'side' },
                { field: metric.key, title: metric.title, format: metric.format === 'd' ? 'd' : '.3f' }],
            } },
        ],
      });
    });
    return { renderer: 'svg', spec: { config: CONFIG, concat: charts, columns: 2 } };
  }

  // ---- several runs side by side ----
  function overlaySpec() {
    const rows = [];
    const names = [];
    data.runs.forEach((run) => {
      const label = run.name + ' (' + run.algorithm + ')';
      names.push(label);
      convergenceRows(run).steps.forEach((step) => rows.push(Object.assign({ run: label }, step)));
    });
    const colour = { field: 'run', type: 'nominal', sort: names, title: null, scale: { scheme: 'tableau10' },
      legend: { orient: 'top', direction: 'horizontal', columns: 3 } };
    return {
      renderer: 'svg',
      spec: {
        config: CONFIG, width: 'container', height: 300, autosize: { type: 'fit-x', contains: 'padding' },
        data: { values: rows },
        encoding: {
          x: { field: 'number', type: 'quantitative', title: 'trial', axis: TRIAL_AXIS },
          y: { field: 'best_objective', type: 'quantitative', title: 'best objective so far', scale: { zero: false } },
          color: colour,
        },
        layer: [
          { mark: { type: 'line', interpolate: 'step-after', strokeWidth: 2.2 } },
          {
            transform: [{ filter: 'datum.improvement' }],
            mark: { type: 'point', filled: true, size: 30 },
            encoding: {
              tooltip: [{ field: 'run' }, { field: 'number', title: 'new best at trial' }, { field: 'best_objective', title: 'best', format: '.4f' },
                { field: 'best_standard_error', title: 'SE', format: '.4f' }],
            },
          },
        ],
      },
    };
  }

  // ---- a sweep's response ----
  // One weight: per measure each point's difference to the reference point (paired by
  // match) with its 95 % band, a dashed rule at the start weight. Two weights: the
  // objective's and the goal difference's means on the grid.
  function sweepSpec(run) {
    const sweep = run.sweep;
    const rows = [];
    sweep.points.forEach((p) => {
      sweep.measures.forEach((m) => {
        const v = p.measures[m];
        if (!v) return;
        const d = p.differences[m] || {};
        rows.push({
          number: p.number, x: p.x[0], y: p.x.length > 1 ? p.x[1] : null, measure: m, mean: v.mean, low: v.low, high: v.high,
          d_mean: valid(d.mean) ? d.mean : null, d_low: valid(d.low) ? d.low : null, d_high: valid(d.high) ? d.high : null, matches: p.matches,
        });
      });
    });
    const axis0 = sweep.axes[0];
    if (sweep.axes.length === 1) {
      const tooltip = [
        { field: 'x', title: axis0.weight, format: '.3f' }, { field: 'measure' },
        { field: 'd_mean', title: 'difference to the reference', format: '+.3f' },
        { field: 'd_low', title: '95 % low', format: '+.3f' }, { field: 'd_high', title: '95 % high', format: '+.3f' },
        { field: 'mean', title: 'mean', format: '.3f' }, { field: 'matches' }, { field: 'number', title: 'trial' },
      ];
      const x = { field: 'x', type: 'quantitative', title: axis0.weight };
      return {
        renderer: 'svg',
        spec: {
          config: CONFIG,
          data: { values: rows },
          facet: { field: 'measure', type: 'nominal', sort: sweep.measures, title: null, header: { labelFontSize: 12, labelFontWeight: 600 } },
          columns: 3,
          spec: {
            width: 250,
            height: 150,
            layer: [
              { transform: [{ filter: 'isValid(datum.d_low)' }], mark: { type: 'area', opacity: 0.25, color: COLOURS.trial }, encoding: { x: x, y: { field: 'd_low', type: 'quantitative', title: 'difference per match (95 %)' }, y2: { field: 'd_high' } } },
              { transform: [{ filter: 'isValid(datum.d_mean)' }], mark: { type: 'line', color: COLOURS.trial, point: true }, encoding: { x: x, y: { field: 'd_mean', type: 'quantitative' }, tooltip: tooltip } },
              { mark: { type: 'rule', color: '#9aa5b1' }, encoding: { y: { datum: 0 } } },
              { mark: { type: 'rule', strokeDash: [4, 3], color: COLOURS.best }, encoding: { x: { datum: axis0.start } } },
            ],
          },
          resolve: { scale: { y: 'independent' } },
        },
      };
    }
    const axis1 = sweep.axes[1];
    const panel = (measure) => ({
      title: measure + ' (mean per match)',
      width: Math.max(180, axis1.values.length * 42),
      height: Math.max(120, axis0.values.length * 30),
      transform: [{ filter: { field: 'measure', equal: measure } }],
      encoding: {
        x: { field: 'y', type: 'ordinal', title: axis1.weight, axis: { format: '.3~f', labelAngle: 0 } },
        y: { field: 'x', type: 'ordinal', title: axis0.weight, sort: 'descending', axis: { format: '.3~f' } },
      },
      layer: [
        {
          mark: { type: 'rect', stroke: '#fff', strokeWidth: 1 },
          encoding: {
            color: { field: 'mean', type: 'quantitative', title: measure, scale: { scheme: 'blueorange' }, legend: { orient: 'bottom', direction: 'horizontal' } },
            tooltip: [
              { field: 'x', title: axis0.weight, format: '.3f' }, { field: 'y', title: axis1.weight, format: '.3f' },
              { field: 'mean', format: '.3f' }, { field: 'low', title: '95 % low', format: '.3f' }, { field: 'high', title: '95 % high', format: '.3f' },
              { field: 'number', title: 'trial' },
            ],
          },
        },
        { mark: { type: 'text', fontSize: 10, color: '#1f2933' }, encoding: { text: { field: 'mean', type: 'quantitative', format: '.2f' } } },
      ],
    });
    return {
      renderer: 'svg',
      spec: { config: CONFIG, data: { values: rows }, hconcat: [panel('objective'), panel('goals')], resolve: { scale: { color: 'independent' } } },
    };
  }

  // ---- a screen's ranking: mu* against sigma, the ten highest named ----
  function screenSpec(run) {
    const rows = run.screen.rows.map((r) => Object.assign({ label: r.situation + ' · ' + r.goal, top: r.rank <= 10 }, r));
    const x = { field: 'mu_star', type: 'quantitative', title: 'μ* (mean |effect| per unit of the range)' };
    const y = { field: 'sigma', type: 'quantitative', title: 'σ (spread of the effects)' };
    return {
      renderer: 'svg',
      spec: {
        config: CONFIG,
        width: 560,
        height: 320,
        data: { values: rows },
        layer: [
          {
            mark: { type: 'point', filled: true, size: 40, color: COLOURS.trial },
            encoding: {
              x: x, y: y,
              tooltip: [{ field: 'rank' }, { field: 'situation' }, { field: 'goal' }, { field: 'mu_star', title: 'μ*', format: '.4f' },
                { field: 'mu_star_se', title: 'μ* SE', format: '.4f' }, { field: 'mu', title: 'μ', format: '+.4f' },
                { field: 'sigma', title: 'σ', format: '.4f' }, { field: 'effects' }],
            },
          },
          { transform: [{ filter: 'datum.top && datum.mu_star > 0' }], mark: { type: 'text', align: 'left', dx: 6, fontSize: 10, color: '#3e4c59' }, encoding: { x: x, y: y, text: { field: 'label' } } },
        ],
      },
    };
  }

  const BUILDERS = {
    screen: screenSpec,
    sweep: sweepSpec,
    convergence: convergenceSpec,
    heatmap: heatmapSpec,
    importance: importanceSpec,
    validation: validationSpec,
    'match-stats': matchStatsSpec,
    overlay: overlaySpec,
  };

  // the trial-weights details open when their link is followed
  function openLinkedDetails() {
    const target = location.hash ? document.getElementById(location.hash.slice(1)) : null;
    if (target && target.tagName === 'DETAILS') target.open = true;
  }
  window.addEventListener('hashchange', openLinkedDetails);
  openLinkedDetails();

  // Draws every chart of the page from `data`; resolves once all are drawn.
  function drawCharts() {
    state.errors = [];
    const jobs = Array.from(document.querySelectorAll('[data-chart]')).map((element) => {
      const kind = element.dataset.chart;
      const run = data.runs[Number(element.dataset.run)];
      let built;
      try {
        built = BUILDERS[kind](run);
      } catch (error) {
        state.errors.push(kind + ': ' + error);
        console.error('teamtune report: cannot build the ' + kind + ' chart:', error);
        return Promise.resolve();
      }
      state.specs[element.id] = built.spec;
      const start = performance.now();
      return vegaEmbed(element, built.spec, { mode: 'vega-lite', actions: false, renderer: built.renderer, tooltip: { theme: 'light' } })
        .then((result) => {
          state.views[element.id] = result.view;
          state.timings[element.id] = performance.now() - start;
        })
        .catch((error) => {
          state.errors.push(kind + ': ' + error);
          console.error('teamtune report: cannot draw the ' + kind + ' chart:', error);
        });
    });
    return Promise.all(jobs).then(() => {
      state.renderMs = performance.now();
      document.documentElement.dataset.rendered = state.errors.length ? 'with-errors' : 'yes';
    });
  }

  state.ready = drawCharts();
  // A served page's live script swaps in the newer page's charts' elements and data, then
  // calls this: the old views are finalised (their listeners and timers go) and every
  // chart is drawn again from `newData`.
  state.redraw = function (newData) {
    Object.values(state.views).forEach((view) => view.finalize());
    state.views = {};
    state.specs = {};
    data = newData;
    state.data = newData;
    state.ready = drawCharts();
    return state.ready;
  };
})();
