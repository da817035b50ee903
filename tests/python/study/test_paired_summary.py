import math
import statistics



def test_paired_summary_pools_the_pairs_of_every_log(tmp_path, study):
    a = [0.5, -0.2, 0.1, 0.3]
    b = [0.0, 0.4]
    logs = []
    for name, values in (("a.txt", a), ("b.txt", b)):
        p = tmp_path / name
        p.write_text("".join(f"pair {i}: T_h small step 1 skip 1 ({v:+.3f}%) T_h large {v:+.3f}% pair contacts {v:+.3f}%\n"
                             for i, v in enumerate(values)))
        logs.append(p)
    rc, out, _ = study("paired-summary", *logs)
    v = a + b
    m, e = statistics.fmean(v), statistics.stdev(v) / math.sqrt(len(v))
    assert rc == 0
    line = next(l for l in out.splitlines() if l.startswith("T_h small"))
    assert f"= {m:+.3f}% +- {e:.3f}% over 6 pairs" in line
    assert "T_z large: fewer than 2 pairs" in out
    assert "(0 batches of 8)" in line and "batch-means error nan%" in line
