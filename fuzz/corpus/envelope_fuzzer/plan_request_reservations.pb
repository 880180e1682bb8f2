*Bsample12&
spectrometerothersample3 (È0„:

sample1