# Five coupler poses of a crank-rocker made up for testing (docs/burmester.md). The four-bar
# (m, pose 1): ground pivots A (0, 0) and B (4, 0); crank |AC| = 1 with C at 60°, C =
# (0.5, 0.8660254037844386); coupler |CD| = 3.5; rocker |BD| = 3, D = (3.3307433592589737,
# 2.9243966127774184). The task frame sits on the coupler at P = (1.103842650700069,
# 3.292004392398213), 2.5 from C and 40° off the line C D, turned by 20° at pose 1; the crank
# turns by 50° from pose to pose. `synth burmester` finds 4 real dyads, among them A-C and B-D,
# and lists this crank-rocker among their 6 four-bars.
mechanism: burmester
units: m
angles: deg
poses:
  - {x: 1.1038426507000689, y: 3.292004392398213, theta: 20}
  - {x: 0.50774857798126993, y: 3.2908398131769698, theta: 14.106038796736103}
  - {x: -0.20048210161915636, y: 2.7302344989380827, theta: 16.778706684810047}
  - {x: -0.57574219339253108, y: 1.9830899415374721, theta: 27.309434939621053}
  - {x: -0.48479880044662776, y: 1.4957537338177009, theta: 41.126863596293688}
