#!/usr/bin/env python3
"""Where the mrb agent's kicks start in matches: the starts of `teamtune learn kick`'s task.

    python3 docs/learning/kick_starts.py [--write STARTS.json] RECORD.json...

A start is a decision at which a player of a decision-layer team begins to play `kick` or
`dribble` (its previous decision played another skill, or it had none) in play-on. For
each start the record's frames give the ball's distance from the player, the ball's
speed (over the two frames either side) and its direction of motion relative to the
player; the start ends at the player's first kick, or unkicked when it plays another
skill first. Prints quantiles and the shares, and how long the kicks took; --write also
writes every start's distance, speed and direction of motion as the table the kick task
draws its starts from (learning/data/kick_starts.json, docs/LEARNING.md, "The kick task").
"""
import bisect
import json
import math
import os
import sys

KICKING = ("kick", "dribble")


def quantiles(values, points=(0.1, 0.25, 0.5, 0.75, 0.9)):
    values = sorted(values)
    if not values:
        return "-"
    return "  ".join(f"q{int(p * 100)} {values[min(len(values) - 1, int(p * len(values)))]:.2f}" for p in points)


def starts_of(record):
    skills = record["skills"]
    columns = record["decision_columns"]
    skill_column = columns.index("skill")
    per_team = record["players_per_team"]
    frames = record["frames"]
    frame_times = [f[0] for f in frames]
    modes = record["modes"]
    # play on and the restarts; not before kick-off, after a goal or at the end
    playing = {i for i, name in enumerate(modes) if name not in ("before_kick_off", "goal", "game_over")}
    kicks = {}  # player -> sorted kick times
    for time_ms, _, player, kicked in record["touches"]:
        if kicked:
            kicks.setdefault(player, []).append(time_ms)
    by_player = {}
    for row in record["decisions"]:
        by_player.setdefault(row[1], []).append((row[0], skills[row[skill_column]] if row[skill_column] >= 0 else None))

    def frame_at(time_ms):
        i = max(0, bisect.bisect_right(frame_times, time_ms) - 1)
        return i, frames[i]

    for player, decisions in by_player.items():
        for k, (time_ms, skill) in enumerate(decisions):
            if skill not in KICKING or (k > 0 and decisions[k - 1][1] in KICKING):
                continue
            i, frame = frame_at(time_ms)
            if frame[2] not in playing or i < 2 or i + 2 >= len(frames):
                continue
            ball = (frame[6] / 1000, frame[7] / 1000)
            px, py = frame[9 + 2 * player] / 1000, frame[10 + 2 * player] / 1000
            before, after = frames[i - 2], frames[i + 2]
            dt = (after[0] - before[0]) / 1000
            velocity = ((after[6] - before[6]) / 1000 / dt, (after[7] - before[7]) / 1000 / dt)
            speed = math.hypot(*velocity)
            to_ball = (ball[0] - px, ball[1] - py)
            distance = math.hypot(*to_ball)
            # the ball moving away from the player (> 0) or towards it (< 0), per unit of speed
            away = (velocity[0] * to_ball[0] + velocity[1] * to_ball[1]) / (speed * distance) if speed > 0.05 and distance > 0 else 0
            # the direction of the ball's motion, counter-clockwise from the line player -> ball
            direction = math.degrees(math.atan2(to_ball[0] * velocity[1] - to_ball[1] * velocity[0],
                                                to_ball[0] * velocity[0] + to_ball[1] * velocity[1]))
            # the start ends at the first later decision with another skill, or the end of play-on
            end = next((t for t, s in decisions[k + 1:] if s not in KICKING), math.inf)
            kick = next((t for t in kicks.get(player, []) if t >= time_ms), math.inf)
            kicked = kick <= end
            yield {"distance": distance, "speed": speed, "away": away, "direction": direction, "kicked": kicked, "mode": modes[frame[2]],
                   "seconds": (kick - time_ms) / 1000 if kicked else None, "skill": skill,
                   "team": "left" if player < per_team else "right"}


def write_table(path, starts, records):
    table = {"format": "teamtune-kick-starts", "version": 1,
             "generated_by": "docs/learning/kick_starts.sh (python3 docs/learning/kick_starts.py --write)",
             "records": records,
             "columns": ["distance_m", "speed_m_s", "direction_deg"],
             "units": "ball centre distance from the player centre; ball speed; direction of the ball's motion, "
                      "counter-clockwise from the line player -> ball",
             "starts": [[round(s["distance"], 3), round(s["speed"], 3), round(s["direction"], 1)] for s in starts]}
    with open(path + ".tmp", "w") as f:
        json.dump(table, f, separators=(",", ":"))
        f.write("\n")
    os.replace(path + ".tmp", path)


def main(paths, write):
    starts = []
    for path in paths:
        with open(path) as f:
            starts.extend(starts_of(json.load(f)))
    if not starts:
        sys.exit("no starts: are these records of matches with an mrb team?")
    print(f"{len(starts)} starts in {len(paths)} matches")
    print("ball distance from the player (m): " + quantiles([s["distance"] for s in starts]))
    print("ball speed (m/s):                  " + quantiles([s["speed"] for s in starts]))
    rolling = [s for s in starts if s["speed"] > 0.1]
    print(f"ball rolling (> 0.1 m/s): {len(rolling) / len(starts):.0%}; of those moving away from the player: "
          f"{sum(1 for s in rolling if s['away'] > 0) / max(1, len(rolling)):.0%}")
    for label, subset in (("all", starts), ("still", [s for s in starts if s["speed"] <= 0.1]), ("rolling", rolling)):
        kicked = [s for s in subset if s["kicked"]]
        print(f"{label:8s}: {len(subset)} starts, kicked {len(kicked) / max(1, len(subset)):.0%}, "
              f"seconds to the kick: " + quantiles([s["seconds"] for s in kicked]))
    restarts = [s for s in starts if s["mode"] != "play_on"]
    print(f"at a restart: {len(restarts) / len(starts):.0%}")
    within = [s for s in starts if s["distance"] <= 5]
    print(f"starts within 5 m: {len(within) / len(starts):.0%}; within 2 m: "
          f"{sum(1 for s in starts if s['distance'] <= 2) / len(starts):.0%}")
    if write:
        write_table(write, starts, [os.path.basename(p) for p in paths])
        print(f"wrote {len(starts)} starts to {write}")


if __name__ == "__main__":
    arguments = sys.argv[1:]
    write = None
    if arguments[:1] == ["--write"] and len(arguments) >= 2:
        write, arguments = arguments[1], arguments[2:]
    if not arguments or arguments[0].startswith("-"):
        sys.exit("usage: kick_starts.py [--write STARTS.json] RECORD.json...")
    main(arguments, write)
