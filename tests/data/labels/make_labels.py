# Regenerates the labelled set from per-character semantic groups (below) and the pair
# list. Usage: python3 make_labels.py RIGS_DIR [--all], where RIGS_DIR/<character>/rig.json
# are charmix-segment outputs of tests/data/characters/<character>. --all writes every
# ordered pair of the characters (the broad set) to ../labels_all instead of PAIRS here.
import json, os, sys
R=sys.argv[1] if len(sys.argv)>1 else '/tmp/rigs'
ALL='--all' in sys.argv[2:]
OUT=os.path.dirname(os.path.abspath(__file__))
if ALL: OUT=os.path.join(os.path.dirname(OUT),'labels_all'); os.makedirs(OUT,exist_ok=True)
def bones(n): return [b['name'] for b in json.load(open(f'{R}/{n}/rig.json'))['bones']]
def roots(n):
  """Bones outside the body tree: not under the body root (the first bone with geometry
  going down the largest subtree) and not above it: IK feet, pole targets, IK roots."""
  b=json.load(open(f'{R}/{n}/rig.json'))['bones']
  idx={x['name']:i for i,x in enumerate(b)}
  ch={i:[] for i in range(len(b))}
  for i,x in enumerate(b):
    if x['parent'] is not None: ch[idx[x['parent']]].append(i)
  sub=[1]*len(b)
  for i in reversed(range(len(b))):
    if b[i]['parent'] is not None: sub[idx[b[i]['parent']]]+=sub[i]
  rs=[i for i,x in enumerate(b) if x['parent'] is None]
  ref=max(rs,key=lambda i:sub[i])
  while b[ref]['part']['vertices']==0 and ch[ref]:
    ref=max(ch[ref],key=lambda c:sub[c])
  keep=set()
  def down(i):
    keep.add(i)
    for c in ch[i]: down(c)
  down(ref)
  p=b[ref]['parent']
  while p is not None: keep.add(idx[p]); p=b[idx[p]]['parent']
  return set(b[i]['name'] for i in range(len(b)) if i not in keep)
G={}
G['cesium_man']=dict(cls='biped', g={
 'torso':['Skeleton_torso_joint_1','Skeleton_torso_joint_2','torso_joint_3'],
 'head':['Skeleton_neck_joint_1','Skeleton_neck_joint_2'],
 'arm.L':['Skeleton_arm_joint_L__4_','Skeleton_arm_joint_L__3_','Skeleton_arm_joint_L__2_'],
 'arm.R':['Skeleton_arm_joint_R','Skeleton_arm_joint_R__2_','Skeleton_arm_joint_R__3_'],
 'leg.L':['leg_joint_L_1','leg_joint_L_2','leg_joint_L_3','leg_joint_L_5'],
 'leg.R':['leg_joint_R_1','leg_joint_R_2','leg_joint_R_3','leg_joint_R_5']})
G['fox']=dict(cls='quadruped', g={
 'torso':['_rootJoint','b_Root_00','b_Hip_01','b_Spine01_02','b_Spine02_03'],
 'head':['b_Neck_04','b_Head_05'],
 'arm.L':['b_LeftUpperArm_09','b_LeftForeArm_010','b_LeftHand_011'],
 'arm.R':['b_RightUpperArm_06','b_RightForeArm_07','b_RightHand_08'],
 'leg.L':['b_LeftLeg01_015','b_LeftLeg02_016','b_LeftFoot01_017','b_LeftFoot02_018'],
 'leg.R':['b_RightLeg01_019','b_RightLeg02_020','b_RightFoot01_021','b_RightFoot02_022'],
 'tail':['b_Tail01_012','b_Tail02_013','b_Tail03_014']})
G['kaykit_animated_character']=dict(cls='toy', g={
 'torso':['Body'],'head':['Head'],'arm.L':['armLeft','handSlotLeft'],'arm.R':['armRight','handSlotRight']})
rm={'torso':['root','hips','spine','chest'],'head':['head']}
for s,S in (('.l','L'),('.r','R')):
  rm['arm.'+S]=[x+s for x in ['upperarm','lowerarm','wrist','hand','handslot']]
  rm['leg.'+S]=[x+s for x in ['upperleg','lowerleg','foot','toes']]
G['kaykit_knight']=dict(cls='biped', g=rm)
G['kaykit_mannequin_medium']=dict(cls='biped', g=rm)
sp={'torso':['Body'],'abdomen':['Body.001','Body.002'],
    'head':['NeckBase','Head','JawBase.L','Pincer.L','JawBase.R','Pincer.R']}
for S in 'LR':
  for k in '1234':
    sp[f'leg{k}.{S}']=[f'Leg{k}{p}.{S}' for p in ['Base','Upper','Mid','Lower','Fore','IK']]
G['luanti_spider']=dict(cls='spider', g=sp)
def quad(tail):
  g={'torso':['root','Body','Back','Hips','Torso','Shoulders'],'head':['Neck','Head']}
  for S in 'LR':
    g['arm.'+S]=[f'{p}.{S}' for p in ['FrontLeg','FrontUpLeg','FrontLowLeg','FrontFoot']]
    g['leg.'+S]=[f'{p}.{S}' for p in ['BackLeg','BackUpLeg','BackLowLeg','BackFoot']]
  if tail: g['tail']=['Tail1','Tail2','Tail3','Tail4']
  return g
G['quaternius_cow']=dict(cls='quadruped', g=quad(True))
G['quaternius_horse']=dict(cls='quadruped', g=quad(True))
G['quaternius_llama']=dict(cls='quadruped', g=quad(False))
kn={'torso':['Bone','Body','Hips','Abdomen','Torso'],'head':['Neck','Head']}
# quaternius_knight's thumbs are misnamed: Thumb.R hangs under LowerArm.L (+x, left side).
kn['arm.L']=['Shoulder.L','UpperArm.L','LowerArm.L','Palm.L','MiddleHand.L','Fingers.L','Thumb.R','Thumb2.R']
kn['arm.R']=['Shoulder.R','UpperArm.R','LowerArm.R','Palm.R','MiddleHand.R','Fingers.R','Thumb.L','Thumb2.L']
for S in 'LR': kn['leg.'+S]=[f'{p}.{S}' for p in ['UpperLeg','LowerLeg','Foot','PoleTarget']]
G['quaternius_knight']=dict(cls='biped', g=kn)
ro={'torso':['Bone','Body','Hips','Abdomen','Torso'],'head':['Neck','Head']}
for S in 'LR':
  ro['arm.'+S]=[f'{p}.{S}' for p in ['Shoulder','UpperArm','LowerArm','Palm1','Palm2','Palm3','Middle1','Middle2','Thumb','Thumb2','Index','Index2','Ring1','Ring2']]
  ro['leg.'+S]=[f'{p}.{S}' for p in ['UpperLeg','LowerLeg','Foot','PoleTarget']]
G['robot_expressive']=dict(cls='biped', g=ro)

for n,v in G.items():
  allb=bones(n); got=[b for g in v['g'].values() for b in g]
  assert sorted(allb)==sorted(got), (n, set(allb)^set(got))

def accept(gs, csrc, cdst, dgroups):
  """Acceptable groups of the other character for group gs."""
  if gs.startswith('leg') and gs[3].isdigit():  # spider leg
    k=int(gs[3]); S=gs[-1]
    c=['arm.'+S] if k<=2 else ['leg.'+S]
    return [x for x in c if x in dgroups], True
  if cdst=='spider':
    if gs.startswith('arm.'): return ['leg1.'+gs[-1],'leg2.'+gs[-1]], False
    if gs.startswith('leg.'): return ['leg3.'+gs[-1],'leg4.'+gs[-1]], False
    if gs=='tail': return ['abdomen'], True
  if gs=='abdomen': return [x for x in ['torso','tail'] if x in dgroups], False
  if gs=='torso' and cdst=='spider': return ['torso','abdomen'], False
  return ([gs] if gs in dgroups else []), False

PAIRS=[('quaternius_horse','quaternius_cow'),('quaternius_cow','quaternius_horse'),
 ('kaykit_knight','kaykit_mannequin_medium'),('kaykit_mannequin_medium','kaykit_knight'),
 ('cesium_man','kaykit_mannequin_medium'),('quaternius_knight','robot_expressive'),
 ('cesium_man','quaternius_knight'),('kaykit_mannequin_medium','kaykit_animated_character'),
 ('robot_expressive','cesium_man'),('cesium_man','fox'),('kaykit_mannequin_medium','quaternius_horse'),
 ('quaternius_knight','quaternius_llama'),('fox','cesium_man'),('fox','quaternius_horse'),
 ('quaternius_horse','quaternius_llama'),('fox','quaternius_llama'),('quaternius_llama','quaternius_cow'),
 ('luanti_spider','quaternius_horse'),('cesium_man','luanti_spider'),('luanti_spider','kaykit_mannequin_medium'),
 ('fox','luanti_spider')]
if ALL: PAIRS=[(a,b) for a in sorted(G) for b in sorted(G) if a!=b]
IDENT={('quaternius_horse','quaternius_cow'),('quaternius_cow','quaternius_horse'),
 ('kaykit_knight','kaykit_mannequin_medium'),('kaykit_mannequin_medium','kaykit_knight')}
for s,d in PAIRS:
  S,D=G[s],G[d]
  def rules(A,B,na,nb):
    out={}
    ra,rb=roots(na),roots(nb)
    for g,bl in A['g'].items():
      acc,vok=accept(g,A['cls'],B['cls'],B['g'])
      other=[x for a in acc for x in B['g'][a]]
      # A hierarchical correspondence cannot pair a chain bone with a detached root (an
      # IK foot, a pole target): such groups may lose bones to void.
      detached=any(x in ra for x in bl) or any(x in rb for x in other)
      out[g]={'bones':bl,'accept':acc,'void_ok': bool(acc) and (vok or len(bl)>len(other) or detached)}
    return out
  doc={'format':'charmix.correspondence-labels/1',
       'source':s,'target':d,
       'note':'Ground truth by semantic groups: a bone is right when all its partners lie in '
              'an accepted group of the other character; it may go to void only when its '
              'group accepts nothing (then it must) or void_ok is set (the group has more '
              'bones than its counterpart, or one of them is a detached root such as an IK '
              'foot, which no hierarchical correspondence can pair with a chain bone).',
       'identity': (s,d) in IDENT,
       'source_groups':rules(S,D,s,d),'target_groups':rules(D,S,d,s)}
  lines=['{']
  for k in ['format','source','target','note','identity']: lines.append(f' {json.dumps(k)}: {json.dumps(doc[k])},')
  for k in ['source_groups','target_groups']:
    lines.append(f' {json.dumps(k)}: {{')
    items=list(doc[k].items())
    for i,(g,v) in enumerate(items):
      lines.append(f'  {json.dumps(g)}: {json.dumps(v)}'+(',' if i<len(items)-1 else ''))
    lines.append(' }'+(',' if k=='source_groups' else ''))
  lines.append('}')
  txt='\n'.join(lines)+'\n'; json.loads(txt)
  open(f'{OUT}/{s}__{d}.json','w').write(txt)
print(len(PAIRS))
