// teamtune serve, the runs page: the table of every run of the database, asked for again
// every POLL_MS (/api/runs). Cells are set as text, never as markup, so a run's name shows
// as written whatever it holds.
(function () {
  'use strict';

  const POLL_MS = 2000;
  // the runs ticked for comparison, kept across the table's redraws
  const state = { polls: 0, errors: 0, runs: null, selected: new Set() };
  window.teamtuneRuns = state;

  const seconds = window.teamtuneFormat.seconds;
  function fixed(x, decimals) { return x === null || x === undefined ? '–' : x.toFixed(decimals); }

  function cell(row, text, className) {
    const td = row.insertCell();
    td.textContent = text;
    if (className) td.className = className;
    return td;
  }

  function show(list) {
    state.runs = list.runs;
    document.getElementById('database').textContent = list.database;
    const body = document.getElementById('runs-body');
    body.replaceChildren();
    list.runs.forEach((run) => {
      const row = body.insertRow();
      row.dataset.run = run.id;
      const tick = document.createElement('input');
      tick.type = 'checkbox';
      tick.checked = state.selected.has(run.id);
      tick.title = 'compare';
      tick.addEventListener('change', () => {
        if (tick.checked) state.selected.add(run.id); else state.selected.delete(run.id);
        showCompare();
      });
      row.insertCell().appendChild(tick);
      cell(row, String(run.id), 'num');
      const name = row.insertCell();
      const link = document.createElement('a');
      link.href = '/runs/' + run.id;
      link.textContent = run.name;
      name.appendChild(link);
      cell(row, run.algorithm);
      const status = cell(row, run.state);
      status.className = 'state state-' + run.state;
      cell(row, String(run.trials), 'num');
      cell(row, String(run.failed), 'num');
      cell(row, run.best_objective === null ? '–' : fixed(run.best_objective, 4) +
        (run.best_standard_error === null ? '' : ' ± ' + fixed(run.best_standard_error, 4)) +
        (run.chosen ? ' (race)' : ''), 'num');
      cell(row, fixed(run.matches_per_second, 2), 'num');
      cell(row, seconds(run.eta_seconds), 'num');
      cell(row, seconds(run.age_seconds), 'num');
    });
    document.getElementById('runs-empty').hidden = list.runs.length > 0;
    const known = new Set(list.runs.map((run) => run.id));
    state.selected.forEach((id) => { if (!known.has(id)) state.selected.delete(id); });
    showCompare();
    document.getElementById('problem').hidden = true;
  }

  // the link to the selected runs side by side, shown from two ticked runs on
  function showCompare() {
    const link = document.getElementById('compare');
    const ids = Array.from(state.selected).sort((a, b) => a - b);
    link.hidden = ids.length < 2;
    link.href = '/compare?runs=' + ids.join(',');
    link.textContent = 'compare runs ' + ids.join(', ');
  }

  function poll() {
    state.polls += 1;
    fetch('/api/runs', { cache: 'no-store' })
      .then((response) => response.json().then((body) => {
        if (!response.ok) throw new Error(body.error || 'HTTP ' + response.status);
        return body;
      }))
      .then(show)
      .catch((error) => {
        state.errors += 1;
        const problem = document.getElementById('problem');
        problem.textContent = error.message;
        problem.hidden = false;
      })
      .finally(() => setTimeout(poll, POLL_MS));
  }
  poll();
})();
