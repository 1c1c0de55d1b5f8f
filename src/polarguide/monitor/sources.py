"""Motion input: recorded CSV logs and live NMEA 0183 streams (UDP, serial port).

Sources
-------
* ``FILE.csv``: a log with the header ``t_s,roll_deg,pitch_deg`` and optionally ``heave_m``
  (roll positive starboard down, pitch positive bow up, heave positive up), replayed as fast as
  possible (``replay="fast"``) or at real time (``replay="realtime"``).
* ``udp://HOST:PORT``: NMEA 0183 sentences in UDP datagrams (IEC 61162-450 style plain lines;
  bind ``0.0.0.0`` to listen on every interface).
* ``serial:///dev/ttyX[?baud=N]``: NMEA 0183 on a serial port (default 4800 baud; MRUs often
  use 9600-115200).

Sentences (parsed with :mod:`pynmea2`)
--------------------------------------
* **XDR** (IEC 61162-1 transducer measurement), angle transducers ``A,<value>,D,<name>``: names
  ``ROLL``/``HEEL`` and ``PITCH``/``PTCH`` (case-insensitive); roll positive starboard down and
  pitch positive bow up, as most MRUs configure them (the standard leaves the sign to the
  device: ``roll_sign``/``pitch_sign`` options flip them).
* **PSXN,23** (Kongsberg Seatex Seapath/MRU proprietary): ``$PSXN,23,roll,pitch,heading,heave``;
  roll positive with the port side up (= starboard down), pitch positive bow up, heave positive
  *down* (as pynmea2's own documentation of the sentence states); heave is turned positive up.
* **PHTRO** (iXblue/Exail proprietary): ``$PHTRO,pitch,M|P,roll,B|T``: pitch with ``M`` bow up
  and ``P`` bow down, roll with ``B`` port down and ``T`` port up (starboard down). The letter
  conventions are RECALLED, UNVERIFIED from the manufacturers' interface documents.

Other sentences (a gyro's HDT, GPS sentences) are counted as ``ignored``, never an error. Live
sentences carry no time of their own: samples are stamped with the receiving computer's
monotonic clock, and a jump of its wall clock is counted (``clock_jumps``) without disturbing
the samples.

Data quality counts (:class:`SourceStats`): ``sentences``, ``samples``, ``bad_sentences``
(unparsable, wrong fields), ``checksum_errors``, ``ignored``, ``gaps`` (no sample for more than
``GAP_S``), ``clock_jumps`` (log time going backwards or jumping ahead by more than
``CLOCK_JUMP_S``, or the wall clock jumping against the monotonic clock), ``bad_rows`` (CSV). None
of these is fatal; only a source that cannot be opened at all (missing file, wrong header, port
that does not exist) is an :class:`~polarguide.errors.InputError`.
"""

from __future__ import annotations

import csv
import math
import os
import socket
import time
from collections.abc import Callable, Iterable, Iterator
from dataclasses import asdict, dataclass
from pathlib import Path
from typing import Any
from urllib.parse import parse_qs, urlparse

from polarguide.errors import InputError

GAP_S = 2.0
"""A pause longer than this between samples is counted as a gap. [s]"""
CLOCK_JUMP_S = 60.0
"""A forward step of the log time larger than this is a clock jump, not a gap. [s]"""
WALL_CLOCK_TOLERANCE_S = 1.0
"""Wall clock against monotonic clock: a disagreement of more than this is a clock jump. [s]"""
CSV_COLUMNS = ("t_s", "roll_deg", "pitch_deg")
"""Required CSV columns (``heave_m`` optional)."""

ROLL_NAMES = {"ROLL", "HEEL"}
PITCH_NAMES = {"PITCH", "PTCH", "PTCH1"}


@dataclass
class Sample:
    """One motion sample (SI): time [s], roll [rad] (starboard down +), pitch [rad] (bow up +),
    heave [m] (up +) or None."""

    t_s: float
    roll_rad: float
    pitch_rad: float
    heave_m: float | None = None


@dataclass
class SourceStats:
    """Data-quality counters of a source (never fatal)."""

    sentences: int = 0
    samples: int = 0
    bad_sentences: int = 0
    checksum_errors: int = 0
    ignored: int = 0
    gaps: int = 0
    clock_jumps: int = 0
    bad_rows: int = 0

    def as_dict(self) -> dict:
        return asdict(self)


class _TimeChecks:
    """Counts gaps and clock jumps of a sequence of sample times; rebases jumps away."""

    def __init__(self, stats: SourceStats):
        self.stats = stats
        self.last = None
        self.offset = 0.0

    def __call__(self, t: float) -> float | None:
        """The sample's time on a continuous axis, or None to drop the sample."""
        if self.last is None:
            self.last = t + self.offset
            return self.last
        tt = t + self.offset
        dt = tt - self.last
        if dt <= 0 or dt > CLOCK_JUMP_S:
            # backwards or far ahead: a clock jump; continue the axis one nominal step on
            self.stats.clock_jumps += 1
            self.offset += self.last - tt + 0.1
            tt = self.last + 0.1
        elif dt > GAP_S:
            self.stats.gaps += 1
        self.last = tt
        return tt


# ----------------------------------------------------------------------------------------------
# CSV logs


def iter_csv(path: str | os.PathLike, *, replay: str = "fast", stats: SourceStats | None = None,
             sleep: Callable[[float], Any] = time.sleep) -> Iterator[Sample]:
    """Samples of a CSV motion log.

    Parameters
    ----------
    path : path-like
        The log (header ``t_s,roll_deg,pitch_deg[,heave_m]``).
    replay : {"fast", "realtime"}
        As fast as possible, or paced at the log's own time.
    stats : SourceStats, optional
        Counters to update (bad rows, gaps, clock jumps).
    sleep : callable
        The pause function of real-time replay (tests pass a fake).

    Yields
    ------
    Sample

    Raises
    ------
    polarguide.errors.InputError
        The file is missing or unreadable, or its header lacks a required column.
    """
    if replay not in ("fast", "realtime"):
        raise InputError("must be 'fast' or 'realtime'", field="--replay", value=replay)
    stats = stats if stats is not None else SourceStats()
    src = str(path)
    p = Path(path)
    try:
        f = open(p, newline="", encoding="utf-8")
    except FileNotFoundError:
        raise InputError("motion log not found", source=src) from None
    except IsADirectoryError:
        raise InputError("is a folder, not a motion log", source=src) from None
    except OSError as exc:
        raise InputError(f"cannot read the motion log ({exc.strerror})", source=src) from None
    with f:
        reader = csv.reader(line for line in f if line.strip() and not line.startswith("#"))
        try:
            header = [h.strip() for h in next(reader)]
        except StopIteration:
            raise InputError("empty motion log (expected the header t_s,roll_deg,pitch_deg)",
                             source=src) from None
        except (UnicodeDecodeError, csv.Error):
            raise InputError("not a text CSV file", source=src) from None
        missing = [c for c in CSV_COLUMNS if c not in header]
        if missing:
            raise InputError(f"header lacks {', '.join(missing)} (expected "
                             f"t_s,roll_deg,pitch_deg[,heave_m])", source=src,
                             field="header", value=",".join(header))
        it, ir, ip = (header.index(c) for c in CSV_COLUMNS)
        ih = header.index("heave_m") if "heave_m" in header else None
        check = _TimeChecks(stats)
        t0_wall, t0_log = None, None
        line_no = 1
        while True:
            try:
                row = next(reader)
            except StopIteration:
                break
            except (UnicodeDecodeError, csv.Error):
                stats.bad_rows += 1
                continue
            line_no += 1
            try:
                t = float(row[it])
                roll = float(row[ir])
                pitch = float(row[ip])
                heave = float(row[ih]) if ih is not None and row[ih].strip() else None
            except (ValueError, IndexError):
                stats.bad_rows += 1
                continue
            if not (math.isfinite(t) and math.isfinite(roll) and math.isfinite(pitch)) or \
                    abs(roll) > 180 or abs(pitch) > 90 or (heave is not None and
                                                          not math.isfinite(heave)):
                stats.bad_rows += 1
                continue
            tt = check(t)
            if replay == "realtime":
                now = time.monotonic()
                if t0_wall is None:
                    t0_wall, t0_log = now, tt
                wait = (tt - t0_log) - (now - t0_wall)
                if wait > 0:
                    sleep(wait)
            stats.samples += 1
            yield Sample(tt, math.radians(roll), math.radians(pitch), heave)


# ----------------------------------------------------------------------------------------------
# NMEA


class NmeaDecoder:
    """Turns NMEA 0183 lines into motion samples, counting what it cannot use.

    Parameters
    ----------
    roll_sign, pitch_sign : float
        +1 or -1: applied to XDR angles whose device uses the opposite sign.
    stats : SourceStats, optional
    """

    def __init__(self, *, roll_sign: float = 1.0, pitch_sign: float = 1.0,
                 stats: SourceStats | None = None):
        self.stats = stats if stats is not None else SourceStats()
        self.roll_sign, self.pitch_sign = roll_sign, pitch_sign
        self._roll = None
        self._pitch = None
        self._heave = None

    def decode(self, line: str) -> tuple[float, float, float] | None:
        """(roll_deg, pitch_deg, heave_m) of a sentence, None if it gives no full sample."""
        import pynmea2  # imported on use: only NMEA sensor sources need it

        line = line.strip()
        if not line:
            return None
        self.stats.sentences += 1
        try:
            msg = pynmea2.parse(line, check=True)
        except pynmea2.ChecksumError:
            self.stats.checksum_errors += 1
            return None
        except (pynmea2.ParseError, ValueError, TypeError, AttributeError, KeyError,
                IndexError):
            self.stats.bad_sentences += 1
            return None
        try:
            return self._values(msg)
        except (ValueError, TypeError, IndexError, AttributeError):
            self.stats.bad_sentences += 1
            return None

    def _values(self, msg):
        import pynmea2  # imported on use: only NMEA sensor sources need it

        if isinstance(msg, pynmea2.types.talker.XDR):
            got = False
            for i in range(msg.num_transducers):
                tr = msg.get_transducer(i)
                if (tr.type or "").upper() != "A" or (tr.units or "D").upper() != "D":
                    continue
                name = (tr.id or "").upper()
                if name in ROLL_NAMES:
                    self._roll = self.roll_sign * _angle(tr.value)
                    got = True
                elif name in PITCH_NAMES:
                    self._pitch = self.pitch_sign * _angle(tr.value, 90.0)
                    got = True
            if not got:
                self.stats.ignored += 1
                return None
            return self._complete()
        manufacturer = getattr(msg, "manufacturer", None)
        if manufacturer == "SXN":
            if getattr(msg, "message_type", None) != 23:
                self.stats.ignored += 1
                return None
            self._roll = _angle(msg.roll)
            self._pitch = _angle(msg.pitch, 90.0)
            hv = msg.heave
            self._heave = -float(hv) if hv is not None and str(hv) != "" else None
            return self._complete()
        if manufacturer == "HTR" and msg.data and msg.data[0] == "O":
            d = msg.data
            pitch = _angle(d[1], 90.0)
            roll = _angle(d[3])
            if d[2].upper() not in ("M", "P") or d[4].upper() not in ("B", "T"):
                raise ValueError("PHTRO direction letters")
            self._pitch = pitch if d[2].upper() == "M" else -pitch
            self._roll = roll if d[4].upper() == "T" else -roll
            return self._complete()
        self.stats.ignored += 1
        return None

    def _complete(self):
        if self._roll is None or self._pitch is None:
            return None
        return self._roll, self._pitch, self._heave


def _angle(text, limit: float = 180.0) -> float:
    v = float(text)
    if not math.isfinite(v) or abs(v) > limit:
        raise ValueError(f"angle out of range: {text}")
    return v


def parse_source(source: str) -> tuple[str, Any, dict]:
    """``("csv", path, {})``, ``("udp", (host, port), {})`` or ``("serial", device, {baud})``.

    Raises
    ------
    polarguide.errors.InputError
        A source that is neither an existing-looking path nor a udp:// or serial:// address.
    """
    s = str(source)
    if s.startswith("udp://"):
        u = urlparse(s)
        if not u.port or u.hostname is None:
            raise InputError("expected udp://HOST:PORT", field="SOURCE", value=s)
        q = {k: v[-1] for k, v in parse_qs(u.query).items()}
        return "udp", (u.hostname, u.port), _nmea_options(q, s)
    if s.startswith("serial://"):
        u = urlparse(s)
        dev = u.path or u.netloc
        if not dev:
            raise InputError("expected serial:///dev/ttyX[?baud=N]", field="SOURCE", value=s)
        q = {k: v[-1] for k, v in parse_qs(u.query).items()}
        opts = _nmea_options(q, s)
        try:
            opts["baud"] = int(q.get("baud", 4800))
        except ValueError:
            raise InputError("baud must be an integer", field="SOURCE baud",
                             value=q.get("baud")) from None
        if opts["baud"] <= 0:
            raise InputError("baud must be positive", field="SOURCE baud", value=opts["baud"])
        return "serial", dev, opts
    if "://" in s:
        raise InputError("unknown source scheme (a CSV log, udp://HOST:PORT or "
                         "serial:///dev/ttyX)", field="SOURCE", value=s)
    return "csv", s, {}


def _nmea_options(q: dict, s: str) -> dict:
    out = {}
    for key in ("roll_sign", "pitch_sign"):
        if key in q:
            if q[key] not in ("1", "-1", "+1"):
                raise InputError("must be 1 or -1", field=f"SOURCE {key}", value=q[key])
            out[key] = float(q[key])
    unknown = set(q) - {"roll_sign", "pitch_sign", "baud"}
    if unknown:
        raise InputError(f"unknown option(s) {', '.join(sorted(unknown))}", field="SOURCE",
                         value=s)
    return out


class _LiveClock:
    """Monotonic time stamps; counts wall-clock jumps."""

    def __init__(self, stats: SourceStats):
        self.stats = stats
        self.m0 = time.monotonic()
        self.w0 = time.time()

    def now(self) -> float:
        m, w = time.monotonic(), time.time()
        if abs((w - self.w0) - (m - self.m0)) > WALL_CLOCK_TOLERANCE_S:
            self.stats.clock_jumps += 1
            self.m0, self.w0 = m, w
        return m


def iter_lines_udp(host: str, port: int, *, timeout_s: float = 1.0,
                   stop: Callable[[], bool] | None = None) -> Iterator[str | None]:
    """Lines received as UDP datagrams; yields None on each timeout (lets callers check stop)."""
    try:
        sock = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
        sock.setsockopt(socket.SOL_SOCKET, socket.SO_REUSEADDR, 1)
        sock.bind((host, port))
    except OSError as exc:
        raise InputError(f"cannot listen on UDP {host}:{port} ({exc.strerror or exc})",
                         field="SOURCE", value=f"udp://{host}:{port}") from None
    sock.settimeout(timeout_s)
    try:
        while stop is None or not stop():
            try:
                data, _ = sock.recvfrom(65535)
            except socket.timeout:
                yield None
                continue
            for line in data.decode("ascii", errors="replace").splitlines():
                yield line
    finally:
        sock.close()


def iter_lines_serial(device: str, baud: int, *, timeout_s: float = 1.0,
                      stop: Callable[[], bool] | None = None) -> Iterator[str | None]:
    """Lines from a serial port; yields None on each timeout."""
    import serial  # imported on use: only serial sensor sources need it

    try:
        port = serial.serial_for_url(device, baudrate=baud, timeout=timeout_s)
    except (serial.SerialException, ValueError, OSError) as exc:
        raise InputError(f"cannot open the serial port ({exc})", field="SOURCE",
                         value=f"serial://{device}") from None
    try:
        while stop is None or not stop():
            raw = port.readline()
            if not raw:
                yield None
                continue
            yield raw.decode("ascii", errors="replace")
    finally:
        port.close()


def iter_nmea(lines: Iterable[str | None], decoder: NmeaDecoder,
              clock: Any = None) -> Iterator[Sample | None]:
    """Samples from an iterable of NMEA lines (None items pass through as None)."""
    clock = clock or _LiveClock(decoder.stats)
    check = _TimeChecks(decoder.stats)
    for line in lines:
        if line is None:
            yield None
            continue
        v = decoder.decode(line)
        if v is None:
            continue
        t = check(clock.now())
        decoder.stats.samples += 1
        yield Sample(t, math.radians(v[0]), math.radians(v[1]), v[2])


def open_source(source: str, *, replay: str = "fast", stats: SourceStats | None = None,
                stop: Callable[[], bool] | None = None
                ) -> tuple[Iterator[Sample | None], SourceStats, str]:
    """Iterator of :class:`Sample` (and None while a live source is silent) of a SOURCE string.

    Returns
    -------
    (iterator, SourceStats, str)
        The samples, their counters and the source kind (``csv``, ``udp``, ``serial``).
    """
    stats = stats if stats is not None else SourceStats()
    kind, where, opts = parse_source(source)
    if kind == "csv":
        return iter_csv(where, replay=replay, stats=stats), stats, kind
    dec = NmeaDecoder(stats=stats, **{k: v for k, v in opts.items() if k != "baud"})
    if kind == "udp":
        lines = iter_lines_udp(where[0], where[1], stop=stop)
    else:
        lines = iter_lines_serial(where, opts["baud"], stop=stop)
    return iter_nmea(lines, dec), stats, kind
