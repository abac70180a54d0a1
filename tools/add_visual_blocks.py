# Adds Scope blocks (joint values; tracking errors on a log axis) and an ArmAnimation to shipped
# diagrams, by adding blocks and links only (text insertion, so each file keeps its layout).
# Usage: python3 tools/add_visual_blocks.py diagrams/scara/*.json diagrams/lecture/*.json
import json, sys, os

def load_robot(diagram_path, d):
    name, ref = next(iter(d['robots'].items()))
    if isinstance(ref, str):
        ref = json.load(open(os.path.join(os.path.dirname(diagram_path), ref)))
    return name, ref

for path in sys.argv[1:]:
    d = json.load(open(path))
    if not d.get('robots'): continue
    names = {b['name'] for b in d['blocks']}
    if 'arm' in names: continue
    rname, robot = load_robot(path, d)
    units = ['m' if j['type'] == 'prismatic' else 'rad' for j in robot['joints']]
    blocks = {b['name']: b for b in d['blocks']}
    def source_of(sink):
        for l in d['links']:
            to = l['to'] if isinstance(l['to'], list) else [l['to']]
            if sink in to: return l
    new_blocks, tf = [], d['simulation']['t_final']
    dt = d['simulation']['dt']
    qlink = source_of('log_q')
    qlabels = [f"{l} [{u}]" for l, u in zip(blocks['log_q']['params']['labels'], units)]
    new_blocks.append({"name": "scope_q", "type": "Scope", "comment": "the joint values, drawn at the end of the run",
                       "params": {"labels": qlabels, "title": d['name'] + ": joint values"}})
    extra = {id(qlink): ['scope_q', 'arm']}
    if 'log_error' in blocks:
        elink = source_of('log_error')
        elabels = [f"{l} [{'rad' if l.endswith('phi') else 'm'}]" for l in blocks['log_error']['params']['labels']]
        new_blocks.append({"name": "scope_error", "type": "Scope", "comment": "the tracking error |e| on a log axis",
                           "params": {"labels": elabels, "log_scale": True, "title": d['name'] + ": tracking error |e|"}})
        extra[id(elink)] = ['scope_error']
    arm = {"robot": rname}
    xd = blocks.get('xd')
    if xd and xd['type'] == 'FromWorkspace' and 'file' in xd['params']:
        arm["desired"] = xd['params']['file']
    hit_period = dt
    if dt > 1.0 / 30: arm["fps"] = max(1, round(1.0 / dt))
    new_blocks.append({"name": "arm", "type": "ArmAnimation", "comment": "the arm moving, with its end effector's path",
                       "params": arm})
    new_links = [{"from": l['from'], "to": extra[id(l)]} for l in d['links'] if id(l) in extra]
    # Text insertion, so the file keeps its own layout: new entries go at the end of each array.
    text = open(path).read()
    links_key = text.index('"links"')
    blocks_end = text.rindex(']', 0, links_key)
    def insert(text, end, items):
        last = text.rindex('}', 0, end) + 1
        add = ''.join(',\n    ' + json.dumps(i) for i in items)
        return text[:last] + add + text[last:]
    links_end = text.rindex(']', 0, text.rindex('}'))
    text = insert(text, links_end, new_links)
    text = insert(text, blocks_end, new_blocks)
    json.loads(text)
    open(path, 'w').write(text)
    print("augmented", path)
