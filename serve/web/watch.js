// teamtune serve, watching a stored match: the server plays it again (the database holds
// a match's seed, teams and state hash, not its frames). Every POLL_MS this page asks for
// the replay's state — asking queues it when it is new — and shows it as text; once the
// replay is done it opens its viewer page, which says whether score and state hash are the
// stored ones. A full queue (503) is asked again, more slowly.
(function () {
  'use strict';

  const POLL_MS = 1000;
  const BUSY_MS = 5000;
  const line = document.getElementById('replay-state');
  const seconds = window.teamtuneFormat.seconds;
  const state = { polls: 0, last: null };
  window.teamtuneWatch = state;

  function show(text, className) {
    line.textContent = text;
    line.className = 'live ' + className;
  }

  function answer(status, body) {
    state.last = body;
    if (status !== 200) {
      show((body && body.error) || 'HTTP ' + status, 'live-failed');
      if (status === 503) setTimeout(poll, BUSY_MS);
      return;
    }
    if (body.state === 'queued') {
      show('waiting for a free worker: ' + body.ahead + (body.ahead === 1 ? ' replay' : ' replays') + ' ahead', 'live-running');
    } else if (body.state === 'running') {
      show('playing the match again: ' + seconds(body.seconds) + ' so far (it took ' + seconds(body.stored_wall_seconds) +
        ' when it was stored)', 'live-running');
    } else if (body.state === 'done') {
      show((body.identical ? 'played again, identical to the stored match' : 'played again, and it differs: ' + body.difference) +
        ' · opening the replay', body.identical ? 'live-finished' : 'live-failed');
      window.location.replace(body.page);
      return;
    } else {
      show('the replay failed: ' + body.error + ' (reload to try again)', 'live-failed');
      return;
    }
    setTimeout(poll, POLL_MS);
  }

  function poll() {
    state.polls += 1;
    fetch(line.dataset.api, { cache: 'no-store' })
      .then((response) => response.json().then((body) => answer(response.status, body)))
      .catch((error) => {
        show('the server did not answer (' + error.message + '); asking again', 'live-unreachable');
        setTimeout(poll, BUSY_MS);
      });
  }

  poll();
})();
