// teamtune serve: what its scripts (runs.js, live.js, watch.js) print the same way; inlined
// before each of them.
window.teamtuneFormat = {
  // a duration in s as "42 s", "17 min" or "2.5 h"; absent as "–"
  seconds(s) {
    if (s === null || s === undefined) return '–';
    if (s < 90) return Math.round(s) + ' s';
    if (s < 5400) return Math.round(s / 60) + ' min';
    return (s / 3600).toFixed(1) + ' h';
  },
};
