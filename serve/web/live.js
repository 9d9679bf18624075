// teamtune serve, a run's page: the report of one run that follows the run while it is
// written. Every POLL_MS it asks the server for the run's activity (a few hundred bytes);
// when it holds trials the page does not show or the status changed it fetches the page again and swaps in its
// <main> and data, and the report's charts are drawn again (teamtuneReport.redraw). It asks
// only the server that served the page (the page's Content-Security-Policy allows no other).
(function () {
  'use strict';

  const POLL_MS = 2000;
  const status = document.getElementById('live');
  const run = status.dataset.run;
  // the trials of the page's data, which may be fewer than the status line's (see swapPage)
  const shown = JSON.parse(document.getElementById('report-data').textContent).runs[0].summary.trials;
  const state = { polls: 0, updates: 0, errors: 0, trials: shown, status: status.dataset.status };
  window.teamtuneLive = state;

  const seconds = window.teamtuneFormat.seconds;

  // the status line, from /api/runs/ID/activity; text only, never markup
  function showActivity(row) {
    const parts = [row.state, row.trials + (row.trials === 1 ? ' trial' : ' trials')];
    if (row.failed > 0) parts.push(row.failed + ' failed');
    if (row.matches_per_second !== null) parts.push(row.matches_per_second.toFixed(2) + ' matches/s');
    if (row.eta_seconds !== null) parts.push('ends in about ' + seconds(row.eta_seconds) + ' (' + row.eta_rule + ')');
    parts.push('latest trial ' + seconds(row.age_seconds) + ' ago');
    const line = document.getElementById('live');
    line.textContent = parts.join(' · ');
    line.className = 'live live-' + row.state;
  }

  function swapPage(html) {
    const page = new DOMParser().parseFromString(html, 'text/html');
    const main = page.querySelector('main');
    const island = page.getElementById('report-data');
    if (!main || !island) throw new Error('the served page has no <main> or data');
    document.querySelector('main').replaceWith(document.adoptNode(main));
    document.getElementById('report-data').textContent = island.textContent;
    const data = JSON.parse(island.textContent);
    // the trials the page now shows: of a long live run, the server may hand out data some
    // trials old (it computes them again only every so often), and then the page asks again
    state.trials = data.runs[0].summary.trials;
    return window.teamtuneReport.redraw(data);
  }

  function poll() {
    state.polls += 1;
    fetch('/api/runs/' + run + '/activity', { cache: 'no-store' })
      .then((response) => {
        if (!response.ok) throw new Error('activity: HTTP ' + response.status);
        return response.json();
      })
      .then((row) => {
        if (row.trials <= state.trials && row.status === state.status) {
          showActivity(row);
          return null;
        }
        return fetch('/runs/' + run, { cache: 'no-store' })
          .then((response) => {
            if (!response.ok) throw new Error('page: HTTP ' + response.status);
            return response.text();
          })
          .then(swapPage)
          .then(() => {
            state.status = row.status;
            state.updates += 1;
            showActivity(row);
          });
      })
      .catch((error) => {
        state.errors += 1;
        const line = document.getElementById('live');
        line.textContent = 'cannot reach teamtune serve (' + error.message + '); trying again';
        line.className = 'live live-unreachable';
      })
      .finally(() => setTimeout(poll, POLL_MS));
  }
  setTimeout(poll, POLL_MS);
})();
