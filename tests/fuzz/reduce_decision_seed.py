#!/usr/bin/env python3
# tests/fuzz/reduce_decision_seed.py IN OUT: the decision_json fuzz seed series_reduced.json, made by
#   H=$(ls data/events/casi/series-leo/leo000000/*.cdm); apsis decide $(echo "$H" | tail -1) --history $H -o d.json
#   tests/fuzz/reduce_decision_seed.py d.json tests/fuzz/seeds/decision_json/series_reduced.json
# (schema 2, with OD quality, realism, history, consequence and a trade space: default_reduced.json
# is schema 1, which make_brief refuses at its first check).
# Shrinks a decision JSON for a fuzz seed: the scaled map's 81 x 81 grids to every 20th node
# (5 x 5), the trade space's 40 x 48 to 5 x 6 keeping the recommended burn's cell, so every
# part make_brief reads is still there and consistent.
import json, os, sys
d = json.load(open(sys.argv[1]))
m = d['scaled']['map']
n = len(m['kp'])
keep = list(range(0, n, 20))
if keep[-1] != n - 1: keep.append(n - 1)
for k, v in list(m.items()):
    if isinstance(v, list) and len(v) == n and v and isinstance(v[0], list):
        m[k] = [[row[j] for j in keep] for i, row in enumerate(v) if i in keep]
    elif k in ('kp', 'ks'):
        m[k] = [v[i] for i in keep]
t = d['mitigation']
nl, nd = len(t['lead_s']), len(t['dv_mps'])
r = t['recommended']
kl = sorted(set([0, nl - 1, nl // 2] + ([r['i_lead']] if isinstance(r, dict) else [])) | set(range(0, nl, 13)))
kd = sorted(set([0, nd - 1, nd // 2] + ([r['i_dv']] if isinstance(r, dict) else [])) | set(range(0, nd, 13)))
for k, v in list(t.items()):
    if isinstance(v, list) and len(v) == nl and v and isinstance(v[0], list):
        t[k] = [[v[i][j] for j in kd] for i in kl]
t['lead_s'] = [t['lead_s'][i] for i in kl]
t['dv_mps'] = [t['dv_mps'][j] for j in kd]
if isinstance(r, dict):
    r['i_lead'] = kl.index(r['i_lead']); r['i_dv'] = kd.index(r['i_dv'])
# The CDMs' paths as the repository names them, not as one machine's checkout does.
text = json.dumps(d, indent=None, ensure_ascii=False)
top = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__)))) + os.sep
open(sys.argv[2], 'w').write(text.replace(json.dumps(top)[1:-1], ''))
