"""Motion sources: CSV logs, NMEA sentences (XDR, PSXN,23, PHTRO), counts that are never fatal."""

from __future__ import annotations

import math
import socket
import threading
import time

import pytest

from polarguide.errors import InputError
from polarguide.monitor import sources as S

# parsing, counting and messages of the motion sources
pytestmark = pytest.mark.regression


def nmea(body: str, bad_checksum: bool = False) -> str:
    c = 0
    for ch in body:
        c ^= ord(ch)
    if bad_checksum:
        c ^= 0x5A
    return f"${body}*{c:02X}"


def test_csv_log_counts_bad_rows_gaps_and_clock_jumps(tmp_path):
    p = tmp_path / "log.csv"
    p.write_text("t_s,roll_deg,pitch_deg,heave_m\n"
                 "0.0,1.0,0.5,0.1\n0.5,2.0,0.4,\n1.0,oops,0.3,0.0\n"
                 "5.0,3.0,0.2,0.0\n"            # gap of 4.5 s
                 "2.0,3.0,0.2,0.0\n"            # clock backwards
                 "2.5,400,0.2,0.0\n"            # impossible roll
                 "3.0,-1.0,0.1,0.0\n")
    st = S.SourceStats()
    out = list(S.iter_csv(p, stats=st))
    assert [round(math.degrees(s.roll_rad), 6) for s in out] == [1.0, 2.0, 3.0, 3.0, -1.0]
    assert out[1].heave_m is None and out[0].heave_m == 0.1
    assert st.bad_rows == 2 and st.gaps == 1 and st.clock_jumps == 1 and st.samples == 5
    times = [s.t_s for s in out]
    assert all(b > a for a, b in zip(times, times[1:]))   # time stays monotonic


def test_csv_realtime_replay_paces_by_log_time(tmp_path):
    p = tmp_path / "log.csv"
    p.write_text("t_s,roll_deg,pitch_deg\n0,0,0\n1,0,0\n2,0,0\n")
    waits = []
    list(S.iter_csv(p, replay="realtime", sleep=waits.append))
    assert len(waits) == 2 and 0.9 < waits[-1] <= 2.0


@pytest.mark.parametrize("text,word", [("", "empty"), ("time,roll\n1,2\n", "t_s")])
def test_csv_bad_header_is_input_error(tmp_path, text, word):
    p = tmp_path / "log.csv"
    p.write_text(text)
    with pytest.raises(InputError, match=word):
        list(S.iter_csv(p))
    with pytest.raises(InputError, match="not found"):
        list(S.iter_csv(tmp_path / "missing.csv"))


def test_nmea_sentences_and_signs():
    d = S.NmeaDecoder()
    # XDR angle transducers, roll and pitch in one sentence
    assert d.decode(nmea("IIXDR,A,-1.5,D,ROLL,A,2.3,D,PITCH")) == (-1.5, 2.3, None)
    # PSXN,23: roll positive port up (= starboard down), pitch bow up, heave positive down
    assert d.decode(nmea("PSXN,23,1.50,-0.40,123.4,0.12")) == (1.5, -0.4, -0.12)
    # PHTRO: pitch M = bow up / P = bow down, roll T = port up / B = port down
    r = d.decode(nmea("PHTRO,1.25,P,2.50,B"))
    assert r[0] == -2.5 and r[1] == -1.25
    r = d.decode(nmea("PHTRO,1.25,M,2.50,T"))
    assert r[0] == 2.5 and r[1] == 1.25
    assert d.stats.bad_sentences == 0 and d.stats.checksum_errors == 0


def test_nmea_xdr_in_two_sentences_and_sign_option():
    d = S.NmeaDecoder(roll_sign=-1.0)
    assert d.decode(nmea("YXXDR,A,4.0,D,ROLL")) is None          # no pitch yet
    assert d.decode(nmea("YXXDR,A,1.0,D,PTCH")) == (-4.0, 1.0, None)


def test_nmea_bad_input_is_counted_not_fatal():
    d = S.NmeaDecoder()
    lines = [nmea("IIXDR,A,1.0,D,ROLL,A,2.0,D,PITCH", bad_checksum=True),
             "garbage that is not NMEA", nmea("PHTRO,abc,M,1.0,T"),
             nmea("PHTRO,1.0,X,1.0,T"), nmea("IIXDR,A,500,D,ROLL,A,1,D,PITCH"),
             nmea("HEHDT,123.4,T"), nmea("IIXDR,C,20.0,C,AIRTEMP"), ""]
    for ln in lines:
        assert d.decode(ln) is None
    st = d.stats
    assert st.checksum_errors == 1
    assert st.bad_sentences == 4
    assert st.ignored == 2


def test_parse_source():
    assert S.parse_source("udp://0.0.0.0:10110") == ("udp", ("0.0.0.0", 10110), {})
    assert S.parse_source("serial:///dev/ttyUSB0?baud=38400") == \
        ("serial", "/dev/ttyUSB0", {"baud": 38400})
    assert S.parse_source("log.csv")[0] == "csv"
    for bad in ("udp://host", "tcp://x:1", "serial:///dev/x?baud=fast", "udp://h:1?foo=1"):
        with pytest.raises(InputError):
            S.parse_source(bad)


def test_udp_stream_end_to_end():
    with socket.socket() as s0:
        s0.bind(("127.0.0.1", 0))
        port = s0.getsockname()[1]
    stop = threading.Event()
    samples, stats, kind = S.open_source(f"udp://127.0.0.1:{port}", stop=stop.is_set)
    got = []

    def reader():
        for s in samples:
            if s is not None:
                got.append(s)
            if len(got) >= 3:
                stop.set()

    th = threading.Thread(target=reader, daemon=True)
    th.start()
    tx = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
    deadline = time.monotonic() + 10
    while not stop.is_set() and time.monotonic() < deadline:
        tx.sendto((nmea("PSXN,23,1.0,2.0,0.0,0.0") + "\r\n" + "junk\r\n").encode(),
                  ("127.0.0.1", port))
        time.sleep(0.05)
    stop.set()
    th.join(5)
    tx.close()
    assert kind == "udp" and len(got) >= 3
    assert math.degrees(got[0].roll_rad) == pytest.approx(1.0)
    assert stats.bad_sentences >= 1


def test_serial_missing_port_is_input_error():
    samples, _, _ = S.open_source("serial:///dev/does-not-exist-pg?baud=9600")
    with pytest.raises(InputError, match="serial"):
        next(iter(samples))
